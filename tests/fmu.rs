//! `dorsal fmu`: the packed FMU (its description, library and resources, its token the library's), its refusals
//! (exit 2, nothing written), and the shared library's C functions driven as a host drives them: a bad input
//! returns fmi3Error with a logged message naming the variable, and the instance lives on.

mod common;

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::io::Read as _;

use common::{dorsal, stderr};
use dorsal_fmu::abi;
use dorsal_fmu::instance::Exported;

fn unzip(path: &std::path::Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    (0..archive.len())
        .map(|i| {
            let mut file = archive.by_index(i).unwrap();
            let mut bytes = Vec::new();
            file.read_to_end(&mut bytes).unwrap();
            (file.name().to_string(), bytes)
        })
        .collect()
}

#[test]
fn the_fmu_holds_its_description_library_and_vehicle_with_one_token() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("remus.fmu");
    let o = dorsal(&[
        "fmu",
        "--out",
        path.to_str().unwrap(),
        "--dof",
        "6",
        "--dorsal-x",
        "0.15",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let files = unzip(&path);
    let os = match std::env::consts::OS {
        "macos" => "darwin",
        other => other,
    };
    let platform = format!("{}-{os}", std::env::consts::ARCH);
    let library = format!("binaries/{platform}/dorsal_fmu{}", std::env::consts::DLL_SUFFIX);
    for name in [
        "modelDescription.xml",
        library.as_str(),
        "resources/vehicle.toml",
        "resources/setup.toml",
    ] {
        assert!(
            files.contains_key(name),
            "{name} in {:?}",
            files.keys().collect::<Vec<_>>()
        );
    }
    let xml = String::from_utf8(files["modelDescription.xml"].clone()).unwrap();
    assert!(xml.contains(r#"fmiVersion="3.0""#) && xml.contains(r#"modelIdentifier="dorsal_fmu""#));
    let vehicle =
        dorsal::model::vehicle::Vehicle::from_toml_str(std::str::from_utf8(&files["resources/vehicle.toml"]).unwrap())
            .unwrap();
    assert_eq!(vehicle.dorsal_fin.x_m, 0.15);
    let exported = Exported::new(vehicle, dorsal::model::motion::Dof::Six).unwrap();
    let token = exported.token();
    assert!(xml.contains(&format!(r#"instantiationToken="{token}""#)));
    assert!(std::str::from_utf8(&files["resources/setup.toml"])
        .unwrap()
        .contains(&token));
    // The fin's parameter starts where the flag put it.
    let x = xml.lines().find(|l| l.contains(r#"name="dorsal_x_m""#)).unwrap();
    assert!(x.contains(r#"start="0.15""#), "{x}");
}

#[test]
fn bad_fmu_flags_exit_2_naming_the_flag_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.fmu");
    let out_s = out.to_str().unwrap();
    let vehicle = dir.path().join("v.toml");
    std::fs::write(
        &vehicle,
        dorsal::model::vehicle::Vehicle::default_remus().to_toml_string(),
    )
    .unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["fmu", "--out", "/nonexistent/dir/x.fmu"], "--out"),
        (vec!["fmu", "--out", "-"], "--out"),
        (vec!["fmu", "--out", out_s, "--dof", "4"], "--dof"),
        (vec!["fmu", "--out", out_s, "--library", "/nonexistent.so"], "--library"),
        (vec!["fmu", "--out", out_s, "--dorsal-x", "5"], "--dorsal-x"),
        (vec!["fmu"], "--out"),
        (
            vec![
                "fmu",
                "--out",
                vehicle.to_str().unwrap(),
                "--vehicle",
                vehicle.to_str().unwrap(),
            ],
            "the same file",
        ),
    ];
    for (args, named) in cases {
        let o = dorsal(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(named), "{args:?}: {}", stderr(&o));
        assert!(!out.exists(), "{args:?} wrote {out_s}");
    }
    assert!(std::fs::read_to_string(&vehicle).unwrap().contains("[hull]"));
}

/// The messages the FMU logged (the host's logger callback).
static LOG: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

unsafe extern "C" fn logger(_env: *mut c_void, status: c_int, _category: *const c_char, message: *const c_char) {
    // SAFETY: the FMU passes a valid C string.
    let text = unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned();
    LOG.lock().unwrap().push(format!("{status}: {text}"));
}

#[test]
fn the_c_functions_refuse_bad_input_with_fmi3_error_and_a_logged_name() {
    const OK: c_int = 0;
    const ERROR: c_int = 3;
    let dir = tempfile::tempdir().unwrap();
    let exported = Exported::new(
        dorsal::model::vehicle::Vehicle::default_remus(),
        dorsal::model::motion::Dof::Three,
    )
    .unwrap();
    for (name, text) in exported.resources() {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let vr = |name: &str| {
        exported
            .variables
            .iter()
            .find(|v| v.name == name)
            .unwrap()
            .value_reference
    };
    let resources = CString::new(format!("{}/", dir.path().display())).unwrap();
    let token = CString::new(exported.token()).unwrap();
    let name = CString::new("test").unwrap();
    let instantiate = |token: &CString| unsafe {
        abi::fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            resources.as_ptr(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            Some(logger),
            std::ptr::null_mut(),
        )
    };
    // A token of another export: no instance, the reason logged.
    let wrong = CString::new("{dorsal-0000000000000000}").unwrap();
    assert!(instantiate(&wrong).is_null());
    assert!(LOG.lock().unwrap().iter().any(|m| m.contains("instantiationToken")));
    let fmu = instantiate(&token);
    assert!(!fmu.is_null());
    let set = |r: u32, v: f64| unsafe { abi::fmi3SetFloat64(fmu, &r, 1, &v, 1) };
    let logged = |needle: &str| {
        LOG.lock()
            .unwrap()
            .iter()
            .any(|m| m.starts_with("3: ") && m.contains(needle))
    };
    assert_eq!(set(vr("rudder_deg"), 99.0), ERROR);
    assert!(logged("rudder_deg: 99 is out of range"));
    assert_eq!(set(vr("tolerance"), f64::NAN), ERROR);
    assert!(logged("tolerance: NaN"));
    assert_eq!(set(vr("x_m"), 1.0), ERROR, "an output cannot be set");
    assert_eq!(set(9999, 1.0), ERROR);
    assert!(logged("value reference 9999"));
    // The instance lives on: a good run after the refusals.
    assert_eq!(set(vr("rudder_deg"), 10.0), OK);
    assert_eq!(abi::fmi3EnterInitializationMode(fmu, false, 0.0, 0.0, true, 10.0), OK);
    assert_eq!(abi::fmi3ExitInitializationMode(fmu), OK);
    let step = |t: f64, h: f64| unsafe {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        abi::fmi3DoStep(fmu, t, h, false, &mut event, &mut terminate, &mut early, &mut last)
    };
    for bad in [0.0, -1.0, f64::NAN] {
        assert_eq!(step(0.0, bad), ERROR, "{bad}");
    }
    assert!(logged("communicationStepSize"));
    assert_eq!(step(0.0, 1.0), OK);
    assert_eq!(step(0.5, 1.0), ERROR, "not the time reached");
    assert_eq!(
        set(vr("dorsal_area_m2"), 0.01),
        ERROR,
        "a parameter after initialization"
    );
    let mut heading = 0.0;
    let r = vr("r_deg_s");
    assert_eq!(unsafe { abi::fmi3GetFloat64(fmu, &r, 1, &mut heading, 1) }, OK);
    assert!(heading > 0.0, "turning to starboard: r = {heading} deg/s");
    assert_eq!(abi::fmi3GetFloat32(fmu), ERROR);
    assert_eq!(abi::fmi3GetFloat32(std::ptr::null_mut()), ERROR);
    assert_eq!(abi::fmi3Terminate(fmu), OK);
    unsafe { abi::fmi3FreeInstance(fmu) };
    assert_eq!(
        unsafe { CStr::from_ptr(abi::fmi3GetVersion()) }.to_str().unwrap(),
        "3.0"
    );
}
