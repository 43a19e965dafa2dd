//! The FMI 3.0 C interface of the shared library (co-simulation): every function of the standard's
//! `fmi3Functions.h` is exported. Those of co-simulation without event mode drive an [`Instance`]; the others
//! (model exchange, scheduled execution, clocks, FMU states, derivatives, the integer, string and binary types
//! dorsal has no variable of) log why and return `fmi3Error`. Every call catches a panic (`fmi3Fatal`, logged):
//! nothing a host passes crashes it.
//!
//! The C types: `fmi3Instance` and `fmi3InstanceEnvironment` are pointers, `fmi3Status` a C `int` (OK 0,
//! Warning 1, Discard 2, Error 3, Fatal 4), `fmi3Boolean` a C `bool`, `fmi3ValueReference` a `uint32_t`.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use crate::instance::{Exported, FmuError, Instance};
use crate::variables::Kind;

const OK: c_int = 0;
const ERROR: c_int = 3;
const FATAL: c_int = 4;

/// `fmi3LogMessageCallback`: (instanceEnvironment, status, category, message).
type LogMessage = Option<unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char)>;

/// What a host's `fmi3Instance` points to.
struct Handle {
    instance: Instance,
    environment: *mut c_void,
    log: LogMessage,
    debug: bool,
}

impl Handle {
    /// Sends `message` to the host's logger (errors always, the rest where debug logging is on).
    fn log(&self, status: c_int, category: &str, message: &str) {
        if status >= ERROR || self.debug {
            send(self.log, self.environment, status, category, message);
        }
    }
}

/// Calls the host's logger `log`, where it gave one.
fn send(log: LogMessage, environment: *mut c_void, status: c_int, category: &str, message: &str) {
    if let Some(log) = log {
        let category = CString::new(category).unwrap_or_default();
        let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the host's callback, called with the environment it gave and two C strings that outlive it.
        unsafe { log(environment, status, category.as_ptr(), message.as_ptr()) };
    }
}

/// Runs `body` on the instance behind `instance`: its error logged and returned as `fmi3Error`, a panic as
/// `fmi3Fatal`, a null instance as `fmi3Error`.
fn with(instance: *mut c_void, call: &str, body: impl FnOnce(&mut Handle) -> Result<c_int, FmuError>) -> c_int {
    if instance.is_null() {
        return ERROR;
    }
    // SAFETY: a non-null fmi3Instance is a Handle this library boxed in fmi3InstantiateCoSimulation and the host
    // has not freed (the standard forbids calls on a freed instance).
    let handle = unsafe { &mut *(instance as *mut Handle) };
    match catch_unwind(AssertUnwindSafe(|| body(handle))) {
        Ok(Ok(status)) => status,
        Ok(Err(e)) => {
            handle.log(ERROR, "logStatusError", &format!("{call}: {e}"));
            ERROR
        }
        Err(_) => {
            handle.log(
                FATAL,
                "logStatusError",
                &format!("{call}: an internal error (a panic) in dorsal"),
            );
            FATAL
        }
    }
}

/// A C array of `n` items as a slice (empty for a null pointer with n = 0).
///
/// # Safety
/// `ptr` points to `n` valid items, or `n` is 0.
unsafe fn items<'a, T>(ptr: *const T, n: usize) -> Result<&'a [T], FmuError> {
    match (ptr.is_null(), n) {
        (_, 0) => Ok(&[]),
        (true, _) => Err(FmuError {
            variable: None,
            message: "a null array".into(),
        }),
        // SAFETY: as the caller promises.
        (false, _) => Ok(unsafe { std::slice::from_raw_parts(ptr, n) }),
    }
}

/// A mutable C array of `n` items as a slice.
///
/// # Safety
/// `ptr` points to `n` valid, writable items, or `n` is 0.
unsafe fn items_mut<'a, T>(ptr: *mut T, n: usize) -> Result<&'a mut [T], FmuError> {
    match (ptr.is_null(), n) {
        (_, 0) => Ok(&mut []),
        (true, _) => Err(FmuError {
            variable: None,
            message: "a null array".into(),
        }),
        // SAFETY: as the caller promises.
        (false, _) => Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) }),
    }
}

fn same_length(n_refs: usize, n_values: usize) -> Result<(), FmuError> {
    if n_refs == n_values {
        Ok(())
    } else {
        Err(FmuError {
            variable: None,
            message: format!("{n_refs} value references but {n_values} values (dorsal's variables are scalars)"),
        })
    }
}

/// `fmi3GetVersion`: "3.0".
#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3InstantiateCoSimulation`: reads the FMU's resources (the vehicle and the setup), checks the token; null
/// (with the reason logged) where they cannot be read or do not match.
///
/// # Safety
/// The strings are null or valid C strings; the callback is null or the host's logger.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    _instance_name: *const c_char,
    instantiation_token: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    logging_on: bool,
    event_mode_used: bool,
    _early_return_allowed: bool,
    _required_intermediate_variables: *const u32,
    _n_required_intermediate_variables: usize,
    instance_environment: *mut c_void,
    log_message: LogMessage,
    _intermediate_update: *mut c_void,
) -> *mut c_void {
    let text = |p: *const c_char| {
        // SAFETY: the host's C string, or null.
        (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    };
    let made = catch_unwind(|| {
        if event_mode_used {
            return Err(FmuError {
                variable: None,
                message: "dorsal's FMU has no event mode (hasEventMode = false)".into(),
            });
        }
        let folder = text(resource_path).map(PathBuf::from).ok_or_else(|| FmuError {
            variable: None,
            message: "no resourcePath: the FMU's vehicle is in its resources folder".into(),
        })?;
        Exported::from_resources(&folder, &text(instantiation_token).unwrap_or_default())
    });
    let fail = |message: String| {
        let text = format!("fmi3InstantiateCoSimulation: {message}");
        send(log_message, instance_environment, ERROR, "logStatusError", &text);
        std::ptr::null_mut()
    };
    match made {
        Ok(Ok(exported)) => Box::into_raw(Box::new(Handle {
            instance: Instance::new(exported),
            environment: instance_environment,
            log: log_message,
            debug: logging_on,
        })) as *mut c_void,
        Ok(Err(e)) => fail(e.to_string()),
        Err(_) => fail("an internal error (a panic) in dorsal".into()),
    }
}

/// `fmi3FreeInstance`.
///
/// # Safety
/// `instance` is null or one this library made and the host has not freed.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: *mut c_void) {
    if !instance.is_null() {
        // SAFETY: as above; boxed by fmi3InstantiateCoSimulation.
        drop(unsafe { Box::from_raw(instance as *mut Handle) });
    }
}

/// `fmi3SetDebugLogging`: debug messages on or off (the categories are not told apart).
#[no_mangle]
pub extern "C" fn fmi3SetDebugLogging(
    instance: *mut c_void,
    logging_on: bool,
    _n_categories: usize,
    _categories: *const *const c_char,
) -> c_int {
    with(instance, "fmi3SetDebugLogging", |h| {
        h.debug = logging_on;
        Ok(OK)
    })
}

/// `fmi3EnterInitializationMode`.
#[no_mangle]
pub extern "C" fn fmi3EnterInitializationMode(
    instance: *mut c_void,
    tolerance_defined: bool,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: bool,
    stop_time: f64,
) -> c_int {
    with(instance, "fmi3EnterInitializationMode", |h| {
        h.instance.enter_initialization(
            tolerance_defined.then_some(tolerance),
            start_time,
            stop_time_defined.then_some(stop_time),
        )?;
        Ok(OK)
    })
}

/// `fmi3ExitInitializationMode`: the run starts.
#[no_mangle]
pub extern "C" fn fmi3ExitInitializationMode(instance: *mut c_void) -> c_int {
    with(instance, "fmi3ExitInitializationMode", |h| {
        h.instance.exit_initialization()?;
        Ok(OK)
    })
}

/// `fmi3Terminate`.
#[no_mangle]
pub extern "C" fn fmi3Terminate(instance: *mut c_void) -> c_int {
    with(instance, "fmi3Terminate", |h| {
        h.instance.terminate();
        Ok(OK)
    })
}

/// `fmi3Reset`: back to the start values, no run.
#[no_mangle]
pub extern "C" fn fmi3Reset(instance: *mut c_void) -> c_int {
    with(instance, "fmi3Reset", |h| {
        h.instance.reset();
        Ok(OK)
    })
}

/// `fmi3GetFloat64`.
///
/// # Safety
/// The arrays hold `n_refs` and `n_values` items.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: *mut c_void,
    value_references: *const u32,
    n_refs: usize,
    values: *mut f64,
    n_values: usize,
) -> c_int {
    with(instance, "fmi3GetFloat64", |h| {
        same_length(n_refs, n_values)?;
        // SAFETY: as the caller promises.
        let (refs, values) = unsafe { (items(value_references, n_refs)?, items_mut(values, n_values)?) };
        for (vr, value) in refs.iter().zip(values) {
            *value = h.instance.get(*vr, Kind::Float64)?;
        }
        Ok(OK)
    })
}

/// `fmi3SetFloat64`: an input or a parameter; a value out of range, NaN or infinite is refused, naming it.
///
/// # Safety
/// The arrays hold `n_refs` and `n_values` items.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: *mut c_void,
    value_references: *const u32,
    n_refs: usize,
    values: *const f64,
    n_values: usize,
) -> c_int {
    with(instance, "fmi3SetFloat64", |h| {
        same_length(n_refs, n_values)?;
        // SAFETY: as the caller promises.
        let (refs, values) = unsafe { (items(value_references, n_refs)?, items(values, n_values)?) };
        for (vr, value) in refs.iter().zip(values) {
            h.instance.set(*vr, Kind::Float64, *value)?;
        }
        Ok(OK)
    })
}

/// `fmi3GetBoolean`.
///
/// # Safety
/// The arrays hold `n_refs` and `n_values` items.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: *mut c_void,
    value_references: *const u32,
    n_refs: usize,
    values: *mut bool,
    n_values: usize,
) -> c_int {
    with(instance, "fmi3GetBoolean", |h| {
        same_length(n_refs, n_values)?;
        // SAFETY: as the caller promises.
        let (refs, values) = unsafe { (items(value_references, n_refs)?, items_mut(values, n_values)?) };
        for (vr, value) in refs.iter().zip(values) {
            *value = h.instance.get(*vr, Kind::Boolean)? != 0.0;
        }
        Ok(OK)
    })
}

/// `fmi3SetBoolean`.
///
/// # Safety
/// The arrays hold `n_refs` and `n_values` items.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: *mut c_void,
    value_references: *const u32,
    n_refs: usize,
    values: *const u8,
    n_values: usize,
) -> c_int {
    with(instance, "fmi3SetBoolean", |h| {
        same_length(n_refs, n_values)?;
        // SAFETY: as the caller promises. A host's fmi3Boolean is read as its byte (any non-zero one true), never
        // as a Rust `bool`, which may only hold 0 or 1.
        let (refs, values) = unsafe { (items(value_references, n_refs)?, items(values, n_values)?) };
        for (vr, value) in refs.iter().zip(values) {
            h.instance
                .set(*vr, Kind::Boolean, if *value != 0 { 1.0 } else { 0.0 })?;
        }
        Ok(OK)
    })
}

/// `fmi3DoStep`: integrates from `current_communication_point` by `communication_step_size` exactly, the inputs
/// changed since the last step applied at its start; a run that ended by itself asks the host to terminate.
///
/// # Safety
/// The output pointers are null or writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: *mut c_void,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> c_int {
    with(instance, "fmi3DoStep", |h| {
        let outcome = h.instance.do_step(current_communication_point, communication_step_size);
        let reached = h.instance.get(0, Kind::Float64).unwrap_or(current_communication_point);
        let ended = outcome.as_ref().is_ok_and(|e| *e);
        // SAFETY: as the caller promises (each is null or writable).
        unsafe {
            for (flag, value) in [
                (event_handling_needed, false),
                (terminate_simulation, ended),
                (early_return, false),
            ] {
                if !flag.is_null() {
                    *flag = value;
                }
            }
            if !last_successful_time.is_null() {
                *last_successful_time = reached;
            }
        }
        if ended {
            let why = h.instance.ended_by().map_or(String::new(), |e| format!("{e:?}"));
            h.log(
                OK,
                "logEvents",
                &format!("the run ended by itself at {reached} s ({why})"),
            );
        }
        outcome.map(|_| OK)
    })
}

/// The functions of the standard dorsal's co-simulation FMU has nothing to do in: each logs why and returns
/// `fmi3Error`. Only the instance is read; the C calling convention lets the caller's further arguments be unused.
macro_rules! not_supported {
    ($($name:ident: $why:literal),* $(,)?) => {$(
        #[doc = concat!("`", stringify!($name), "`: ", $why, " (fmi3Error).")]
        #[no_mangle]
        pub extern "C" fn $name(instance: *mut c_void) -> c_int {
            with(instance, stringify!($name), |_| {
                Err(FmuError { variable: None, message: concat!("not supported: ", $why).into() })
            })
        }
    )*};
}

not_supported! {
    fmi3EnterEventMode: "no event mode",
    fmi3EnterStepMode: "no event mode (step mode follows initialization)",
    fmi3GetFloat32: "no Float32 variables",
    fmi3GetInt8: "no Int8 variables",
    fmi3GetUInt8: "no UInt8 variables",
    fmi3GetInt16: "no Int16 variables",
    fmi3GetUInt16: "no UInt16 variables",
    fmi3GetInt32: "no Int32 variables",
    fmi3GetUInt32: "no UInt32 variables",
    fmi3GetInt64: "no Int64 variables",
    fmi3GetUInt64: "no UInt64 variables",
    fmi3GetString: "no String variables",
    fmi3GetBinary: "no Binary variables",
    fmi3GetClock: "no clocks",
    fmi3SetFloat32: "no Float32 variables",
    fmi3SetInt8: "no Int8 variables",
    fmi3SetUInt8: "no UInt8 variables",
    fmi3SetInt16: "no Int16 variables",
    fmi3SetUInt16: "no UInt16 variables",
    fmi3SetInt32: "no Int32 variables",
    fmi3SetUInt32: "no UInt32 variables",
    fmi3SetInt64: "no Int64 variables",
    fmi3SetUInt64: "no UInt64 variables",
    fmi3SetString: "no String variables",
    fmi3SetBinary: "no Binary variables",
    fmi3SetClock: "no clocks",
    fmi3GetNumberOfVariableDependencies: "no dependency information",
    fmi3GetVariableDependencies: "no dependency information",
    fmi3GetFMUState: "canGetAndSetFMUState = false",
    fmi3SetFMUState: "canGetAndSetFMUState = false",
    fmi3FreeFMUState: "canGetAndSetFMUState = false",
    fmi3SerializedFMUStateSize: "canSerializeFMUState = false",
    fmi3SerializeFMUState: "canSerializeFMUState = false",
    fmi3DeserializeFMUState: "canSerializeFMUState = false",
    fmi3GetDirectionalDerivative: "no directional derivatives",
    fmi3GetAdjointDerivative: "no adjoint derivatives",
    fmi3EnterConfigurationMode: "no structural parameters",
    fmi3ExitConfigurationMode: "no structural parameters",
    fmi3GetIntervalDecimal: "no clocks",
    fmi3GetIntervalFraction: "no clocks",
    fmi3GetShiftDecimal: "no clocks",
    fmi3GetShiftFraction: "no clocks",
    fmi3SetIntervalDecimal: "no clocks",
    fmi3SetIntervalFraction: "no clocks",
    fmi3SetShiftDecimal: "no clocks",
    fmi3SetShiftFraction: "no clocks",
    fmi3EvaluateDiscreteStates: "no event mode",
    fmi3UpdateDiscreteStates: "no event mode",
    fmi3EnterContinuousTimeMode: "co-simulation only (no model exchange)",
    fmi3CompletedIntegratorStep: "co-simulation only (no model exchange)",
    fmi3SetTime: "co-simulation only (no model exchange)",
    fmi3SetContinuousStates: "co-simulation only (no model exchange)",
    fmi3GetContinuousStateDerivatives: "co-simulation only (no model exchange)",
    fmi3GetEventIndicators: "co-simulation only (no model exchange)",
    fmi3GetContinuousStates: "co-simulation only (no model exchange)",
    fmi3GetNominalsOfContinuousStates: "co-simulation only (no model exchange)",
    fmi3GetNumberOfEventIndicators: "co-simulation only (no model exchange)",
    fmi3GetNumberOfContinuousStates: "co-simulation only (no model exchange)",
    fmi3GetOutputDerivatives: "no output derivatives",
    fmi3ActivateModelPartition: "co-simulation only (no scheduled execution)",
}

/// `fmi3InstantiateModelExchange`: not supported (co-simulation only): null.
#[no_mangle]
pub extern "C" fn fmi3InstantiateModelExchange() -> *mut c_void {
    std::ptr::null_mut()
}

/// `fmi3InstantiateScheduledExecution`: not supported (co-simulation only): null.
#[no_mangle]
pub extern "C" fn fmi3InstantiateScheduledExecution() -> *mut c_void {
    std::ptr::null_mut()
}
