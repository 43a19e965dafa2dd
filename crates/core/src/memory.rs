//! The memory of large buffers: the allocator that dorsal's programs (the `dorsal` binary, the Python extension)
//! install, which backs every large allocation with transparent huge pages.
//!
//! A run keeps its output samples and its dense solution in two buffers of up to megabytes (a 65 s turn at 50 Hz:
//! 3,251 samples, 780 KiB; an hour: 43 MB), written once from start to end. Each 4 KiB page of a fresh buffer
//! costs a page fault on its first write, about 2.5 µs on the CI's virtual machines, which made a short command's
//! run a third slower than the engine's work (`docs/performance.md`). A 2 MiB huge page costs one fault and its
//! zeroing, about 0.1 ms: less than 50 small pages. A process that runs many maneuvers (a sweep, a Python session,
//! the lab) reuses its freed large buffers, already backed, as the system allocator reuses its heap.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Mutex;

/// An allocation of this many bytes or more is a large one ([`HugePageAllocator`]): more than the 50 small pages
/// whose faults cost what one huge page does.
const LARGE_BYTES: usize = 256 << 10;

/// The size and alignment of a huge page (x86-64 and AArch64 Linux).
const HUGE_PAGE_BYTES: usize = 2 << 20;

/// How many freed large buffers are kept for reuse: a few runs in flight on each core.
const KEPT_BUFFERS: usize = 8;

/// The most bytes the kept buffers hold in all: a few hour-long runs (43 MB of samples at 50 Hz).
const KEPT_BYTES: usize = 128 << 20;

/// The freed large buffers kept for reuse: (address, size in bytes), a size of 0 for an empty slot. The lock is
/// never held while allocating.
static KEPT: Mutex<[(usize, usize); KEPT_BUFFERS]> = Mutex::new([(0, 0); KEPT_BUFFERS]);

/// A kept buffer of exactly `size` bytes, taken from the kept ones.
fn take_kept(size: usize) -> Option<*mut u8> {
    let mut kept = KEPT.lock().unwrap_or_else(|e| e.into_inner());
    let slot = kept.iter_mut().find(|(_, s)| *s == size)?;
    let (address, _) = std::mem::take(slot);
    Some(address as *mut u8)
}

/// Keeps the freed buffer `ptr` of `size` bytes for reuse, where a slot and the byte budget allow.
fn keep(ptr: *mut u8, size: usize) -> bool {
    let mut kept = KEPT.lock().unwrap_or_else(|e| e.into_inner());
    let held: usize = kept.iter().map(|(_, s)| s).sum();
    if held + size > KEPT_BYTES {
        return false;
    }
    let Some(slot) = kept.iter_mut().find(|(_, s)| *s == 0) else {
        return false;
    };
    *slot = (ptr as usize, size);
    true
}

/// The system allocator, except that (on Linux) an allocation of 256 KiB or more is rounded up to whole 2 MiB
/// huge pages, aligned to one, and advised to be backed by transparent huge pages (`madvise(MADV_HUGEPAGE)`) before
/// it is first written. Where the system has transparent huge pages off, the advice does nothing and the
/// allocation is the system's, aligned. A freed large buffer is kept for the next one of its size (up to
/// `KEPT_BUFFERS` of them, `KEPT_BYTES` in all), so that a process running maneuver after maneuver touches fresh
/// memory only for its first. Elsewhere it is the system allocator.
pub struct HugePageAllocator;

/// The layout a large allocation is made with: whole huge pages, aligned to one.
fn large_layout(layout: Layout) -> Option<Layout> {
    if !cfg!(target_os = "linux") || layout.size() < LARGE_BYTES {
        return None;
    }
    let size = layout.size().checked_next_multiple_of(HUGE_PAGE_BYTES)?;
    Layout::from_size_align(size, layout.align().max(HUGE_PAGE_BYTES)).ok()
}

/// Advises the kernel to back the `len` bytes from `start` (whole huge pages, aligned) with huge pages; the advice
/// is all it is: an error changes nothing.
fn advise_huge_pages(start: *mut u8, len: usize) {
    #[cfg(target_os = "linux")]
    // SAFETY: the range is an allocation just made, and MADV_HUGEPAGE only advises how its pages are backed: it
    // neither reads, writes nor frees them.
    unsafe {
        libc::madvise(start.cast(), len, libc::MADV_HUGEPAGE);
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (start, len);
}

// SAFETY: every call goes to the system allocator; a large allocation is made, freed and moved with the layout
// `large_layout` gives it, the same each time.
unsafe impl GlobalAlloc for HugePageAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let Some(large) = large_layout(layout) else {
            return unsafe { System.alloc(layout) };
        };
        if large.align() == HUGE_PAGE_BYTES {
            if let Some(kept) = take_kept(large.size()) {
                return kept;
            }
        }
        let start = unsafe { System.alloc(large) };
        if !start.is_null() {
            advise_huge_pages(start, large.size());
        }
        start
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if large_layout(layout).is_none() {
            return unsafe { System.alloc_zeroed(layout) };
        }
        // Advised first, then zeroed: the zeroing is the first write, which the huge pages take.
        let start = unsafe { self.alloc(layout) };
        if !start.is_null() {
            unsafe { start.write_bytes(0, layout.size()) };
        }
        start
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        let Some(large) = large_layout(layout) else {
            return unsafe { System.dealloc(ptr, layout) };
        };
        if large.align() != HUGE_PAGE_BYTES || !keep(ptr, large.size()) {
            unsafe { System.dealloc(ptr, large) }
        }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: the caller guarantees that `new_size`, rounded up to the alignment, does not overflow `isize`.
        let new_layout = unsafe { Layout::from_size_align_unchecked(new_size, layout.align()) };
        match (large_layout(layout), large_layout(new_layout)) {
            (None, None) => unsafe { System.realloc(ptr, layout, new_size) },
            // Within the huge pages it has: nothing to move.
            (Some(old), Some(new)) if old == new => ptr,
            _ => {
                let moved = unsafe { self.alloc(new_layout) };
                if !moved.is_null() {
                    unsafe {
                        std::ptr::copy_nonoverlapping(ptr, moved, layout.size().min(new_size));
                        self.dealloc(ptr, layout);
                    }
                }
                moved
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_allocations_are_whole_aligned_huge_pages_and_small_ones_the_systems() {
        let small = Layout::from_size_align(LARGE_BYTES - 1, 8).unwrap();
        assert_eq!(large_layout(small), None);
        let large = large_layout(Layout::from_size_align(780 << 10, 8).unwrap());
        if cfg!(target_os = "linux") {
            let large = large.unwrap();
            assert_eq!((large.size(), large.align()), (HUGE_PAGE_BYTES, HUGE_PAGE_BYTES));
            let two = large_layout(Layout::from_size_align(HUGE_PAGE_BYTES + 1, 8).unwrap()).unwrap();
            assert_eq!(two.size(), 2 * HUGE_PAGE_BYTES);
        } else {
            assert_eq!(large, None);
        }
    }

    #[test]
    fn a_buffer_keeps_its_contents_as_it_grows_and_shrinks_across_the_threshold() {
        let a = HugePageAllocator;
        let layout = Layout::from_size_align(1000, 8).unwrap();
        unsafe {
            let mut p = a.alloc_zeroed(layout);
            assert!(!p.is_null());
            assert!((0..1000).all(|i| *p.add(i) == 0));
            for i in 0..1000 {
                *p.add(i) = (i % 251) as u8;
            }
            let mut size = 1000;
            // Up into the large ones, within one huge page, over two, and back down.
            for new_size in [LARGE_BYTES + 5, LARGE_BYTES + 9000, 3 * HUGE_PAGE_BYTES, 600, 100] {
                p = a.realloc(p, Layout::from_size_align(size, 8).unwrap(), new_size);
                assert!(!p.is_null());
                assert!(
                    (0..new_size.min(1000)).all(|i| *p.add(i) == (i % 251) as u8),
                    "{new_size}"
                );
                if cfg!(target_os = "linux") && new_size >= LARGE_BYTES {
                    assert_eq!(p as usize % HUGE_PAGE_BYTES, 0);
                }
                size = new_size;
            }
            a.dealloc(p, Layout::from_size_align(size, 8).unwrap());
            // A freed buffer of one huge page is the next one's, already backed.
            let one = Layout::from_size_align(780 << 10, 8).unwrap();
            let first = a.alloc(one);
            a.dealloc(first, one);
            let second = a.alloc(one);
            if cfg!(target_os = "linux") {
                assert_eq!(first, second);
            }
            a.dealloc(second, one);
        }
    }
}
