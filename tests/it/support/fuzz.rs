//! A small fuzzer on stable Rust for the readers of outside bytes: it mutates valid seed
//! files (truncation, bit flips, overwritten runs, huge or negative counts and lengths, NaN
//! and infinities in text and binary, deleted, repeated and spliced chunks, stray syntax)
//! and runs a reader on each input, counting panics, inputs slower than [`SLOW`] (CPU time)
//! or [`STUCK`] (wall time), and
//! allocations larger than the input can justify ([`alloc_limit`]). Crashing inputs are
//! written under `target/fuzz-failures/` to be kept as regression cases
//! (`tests/fuzz-regressions/<target>/`), which every run replays first.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Once;
use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// An input whose reader spends longer than this on the CPU counts as a hang.
pub const SLOW: Duration = Duration::from_secs(1);
/// ... and so does one that takes longer than this on the wall clock (a reader that blocks).
pub const STUCK: Duration = Duration::from_secs(10);

/// CPU time the calling thread has used: unlike wall time, a loaded machine does not inflate it.
fn thread_cpu_time() -> Duration {
    let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes into the timespec it is given and nothing else.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0;
    if ok { Duration::new(t.tv_sec as u64, t.tv_nsec as u32) } else { Duration::ZERO }
}

thread_local! {
    /// Largest single allocation (bytes) on this thread while it is watched, or `None`.
    static WATCHED: Cell<Option<usize>> = const { Cell::new(None) };
    /// Whether this thread is fuzzing: its panics are expected findings, not printed.
    static QUIET: Cell<bool> = const { Cell::new(false) };
}

/// The system allocator, recording the largest allocation of a watched thread (the test
/// binary's `#[global_allocator]`; unwatched threads pay one thread-local read).
pub struct TrackingAllocator;

fn note(size: usize) {
    // `try_with`: the thread-local may be gone while a thread exits.
    let _ = WATCHED.try_with(|w| {
        if let Some(peak) = w.get() {
            w.set(Some(peak.max(size)));
        }
    });
}

unsafe impl GlobalAlloc for TrackingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(new_size);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// The largest single allocation a reader may make for an input of `len` bytes: what the
/// input can fill (64 bytes of parsed data per input byte is generous for every reader
/// here) plus 64 MiB for fixed buffers. A count read from the input and trusted is caught.
pub fn alloc_limit(len: usize) -> usize {
    (64 << 20) + 64 * len
}

/// One reader of outside bytes and its valid seeds.
pub struct Target<'a> {
    pub name: &'static str,
    pub seeds: Vec<Vec<u8>>,
    /// Reads one input; its result (error or value) is dropped: only panics, time and
    /// allocations count.
    pub read: &'a (dyn Fn(&[u8]) + Sync),
}

/// What a run found.
#[derive(Debug, Default)]
pub struct Findings {
    pub inputs: usize,
    /// Inputs (as written under `target/fuzz-failures/`) and what went wrong.
    pub failures: Vec<(PathBuf, String)>,
    /// The most CPU time one input took.
    pub slowest: Duration,
    pub largest_alloc: usize,
}

impl Findings {
    /// Panics naming every failing input, if any.
    pub fn assert_clean(&self, name: &str) {
        let listed: Vec<String> =
            self.failures.iter().take(10).map(|(path, why)| format!("  {}: {why}", path.display())).collect();
        assert!(
            self.failures.is_empty(),
            "{name}: {} of {} inputs failed:\n{}",
            self.failures.len(),
            self.inputs,
            listed.join("\n")
        );
    }
}

fn quiet_panics() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(Cell::get) {
                default(info);
            }
        }));
    });
}

/// Runs `read` on `input`: the failure, if any.
fn check(target: &Target, input: &[u8]) -> (Option<String>, Duration, usize) {
    WATCHED.with(|w| w.set(Some(0)));
    QUIET.with(|q| q.set(true));
    let (started, cpu_started) = (Instant::now(), thread_cpu_time());
    let outcome = catch_unwind(AssertUnwindSafe(|| (target.read)(input)));
    let (wall, elapsed) = (started.elapsed(), thread_cpu_time().saturating_sub(cpu_started));
    QUIET.with(|q| q.set(false));
    let peak = WATCHED.with(|w| w.replace(None)).unwrap_or(0);
    let failure = if let Err(payload) = outcome {
        let message = payload
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        Some(format!("panicked: {message}"))
    } else if elapsed > SLOW || wall > STUCK {
        Some(format!("took {:.2} s of CPU, {:.2} s of wall time", elapsed.as_secs_f64(), wall.as_secs_f64()))
    } else if peak > alloc_limit(input.len()) {
        Some(format!("allocated {peak} bytes at once for {} input bytes", input.len()))
    } else {
        None
    };
    (failure, elapsed, peak)
}

/// The regression inputs kept for `name`.
pub fn regressions(name: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz-regressions").join(name);
    let mut files: Vec<PathBuf> =
        std::fs::read_dir(&dir).into_iter().flatten().flatten().map(|e| e.path()).filter(|p| p.is_file()).collect();
    files.sort();
    files.into_iter().map(|p| (p.clone(), std::fs::read(&p).expect("regression input"))).collect()
}

fn keep_failure(name: &str, index: usize, input: &[u8]) -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fuzz-failures").join(name);
    let path = dir.join(format!("{index:08}.bin"));
    // Best effort: the failure is reported whether or not it could be kept.
    let _ = std::fs::create_dir_all(&dir).and_then(|()| std::fs::write(&path, input));
    path
}

/// Replays the kept regressions of `target`, then runs `inputs` mutated inputs from `seed`
/// (in parallel; input `i` depends only on `seed` and `i`, so a failure is reproducible).
pub fn fuzz(target: &Target, inputs: usize, seed: u64) -> Findings {
    assert!(!target.seeds.is_empty(), "{}: no seeds", target.name);
    quiet_panics();
    let mut findings = Findings::default();
    for (path, input) in regressions(target.name) {
        let (failure, elapsed, peak) = check(target, &input);
        findings.inputs += 1;
        findings.slowest = findings.slowest.max(elapsed);
        findings.largest_alloc = findings.largest_alloc.max(peak);
        if let Some(why) = failure {
            findings.failures.push((path, why));
        }
    }
    // Unmutated seeds first: each must read cleanly, or the fuzzing starts from nothing.
    for seed in &target.seeds {
        let (failure, _, _) = check(target, seed);
        assert!(failure.is_none(), "{}: a seed fails: {failure:?}", target.name);
    }
    let results: Vec<(Option<(PathBuf, String)>, Duration, usize)> = (0..inputs)
        .into_par_iter()
        .map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
            let input = mutate(&target.seeds, &mut rng);
            let (failure, elapsed, peak) = check(target, &input);
            (failure.map(|why| (keep_failure(target.name, i, &input), why)), elapsed, peak)
        })
        .collect();
    for (failure, elapsed, peak) in results {
        findings.inputs += 1;
        findings.slowest = findings.slowest.max(elapsed);
        findings.largest_alloc = findings.largest_alloc.max(peak);
        findings.failures.extend(failure);
    }
    findings
}

/// Numbers that break counts, lengths and arithmetic, as text.
const TEXT_NUMBERS: [&str; 16] = [
    "0",
    "-1",
    "1",
    "255",
    "65536",
    "2147483648",
    "4294967295",
    "18446744073709551615",
    "99999999999999999999999",
    "1e308",
    "-1e308",
    "1e-400",
    "nan",
    "inf",
    "-inf",
    ".NaN",
];

/// Syntax of the text formats here (YAML, JSON, PLY headers, URScript replies).
const TOKENS: [&str; 20] = [
    "\n",
    " ",
    ":",
    "- ",
    "[",
    "]",
    "{",
    "}",
    ",",
    "\"",
    "'",
    "\0",
    "~",
    "null",
    "true",
    "&a ",
    "*a",
    "!!binary ",
    "property list uint int vertex_indices\n",
    "element vertex 4294967295\n",
];

fn interesting_bytes(rng: &mut ChaCha8Rng) -> Vec<u8> {
    match rng.random_range(0..10) {
        0 => u32::MAX.to_le_bytes().to_vec(),
        1 => u32::MAX.to_be_bytes().to_vec(),
        2 => (i32::MAX as u32 + 1).to_le_bytes().to_vec(),
        3 => u16::MAX.to_le_bytes().to_vec(),
        4 => f32::NAN.to_le_bytes().to_vec(),
        5 => f64::INFINITY.to_le_bytes().to_vec(),
        6 => f64::NAN.to_be_bytes().to_vec(),
        7 => (-1.0f32).to_le_bytes().to_vec(),
        8 => u64::MAX.to_le_bytes().to_vec(),
        _ => vec![0; rng.random_range(1..9)],
    }
}

/// Byte ranges of ASCII digit runs (with sign, point and exponent), for number swaps.
fn number_spans(input: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < input.len() {
        if input[i].is_ascii_digit() {
            let start = if i > 0 && input[i - 1] == b'-' { i - 1 } else { i };
            let mut end = i;
            while end < input.len() && (input[end].is_ascii_digit() || b".eE+-".contains(&input[end])) {
                end += 1;
            }
            spans.push((start, end));
            i = end;
        } else {
            i += 1;
        }
    }
    spans
}

/// One to four stacked mutations of a random seed.
pub fn mutate(seeds: &[Vec<u8>], rng: &mut ChaCha8Rng) -> Vec<u8> {
    let mut input = seeds[rng.random_range(0..seeds.len())].clone();
    for _ in 0..rng.random_range(1..=4) {
        let len = input.len();
        let at = if len == 0 { 0 } else { rng.random_range(0..len) };
        match rng.random_range(0..10) {
            0 => input.truncate(at),
            1 => {
                for _ in 0..rng.random_range(1..=8) {
                    if !input.is_empty() {
                        let i = rng.random_range(0..input.len());
                        input[i] ^= 1 << rng.random_range(0..8);
                    }
                }
            }
            2 => {
                let end = (at + rng.random_range(1..=16)).min(len);
                for b in &mut input[at..end] {
                    *b = rng.random();
                }
            }
            3 => {
                let bytes = interesting_bytes(rng);
                let end = (at + bytes.len()).min(len);
                input.splice(at..end, bytes);
            }
            4 => {
                let spans = number_spans(&input);
                if !spans.is_empty() {
                    let (start, end) = spans[rng.random_range(0..spans.len())];
                    let number = TEXT_NUMBERS[rng.random_range(0..TEXT_NUMBERS.len())];
                    input.splice(start..end, number.bytes());
                }
            }
            5 => {
                let token = TOKENS[rng.random_range(0..TOKENS.len())];
                input.splice(at..at, token.bytes());
            }
            6 => {
                let end = (at + rng.random_range(1..=64)).min(len);
                input.drain(at..end);
            }
            7 => {
                let end = (at + rng.random_range(1..=64)).min(len);
                let chunk = input[at..end].to_vec();
                for _ in 0..rng.random_range(1..=4) {
                    input.splice(at..at, chunk.iter().copied());
                }
            }
            8 => {
                let other = &seeds[rng.random_range(0..seeds.len())];
                let from = if other.is_empty() { 0 } else { rng.random_range(0..other.len()) };
                input.truncate(at);
                input.extend_from_slice(&other[from..]);
            }
            _ => {
                let n = rng.random_range(1..=32);
                let bytes: Vec<u8> = (0..n).map(|_| rng.random()).collect();
                input.splice(at..at, bytes);
            }
        }
    }
    input
}

/// Inputs per target: `BINPICK_FUZZ_INPUTS`, else `default`.
pub fn inputs(default: usize) -> usize {
    std::env::var("BINPICK_FUZZ_INPUTS").ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}
