//! crf-pil: processor-in-the-loop run of the controller. The controller runs on a Cortex-M
//! (examples/embedded/c, libcrf_controller.a) under qemu-system-arm; the plant runs here, in
//! the call order of `crf::sim::run`; the same scenario then runs all on the host and e1 is
//! compared at every sample. One line per case on stdout:
//!   PIL <law> <scenario>: max |Δe1| = <value> rad over <n> samples
//! and exit status 1 when a difference exceeds the tolerance or the link fails.

mod frame;
mod layout;
mod link;

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::Parser;
use crf::capi::CrfControllerParams;
use crf::control::Algorithm;
use crf::robot::Plant;
use crf::sim::Scenario;
use crf::sim::campaign::Draw;
use nalgebra::Vector2;

use frame::{f64_at, u32_at};
use link::Link;

#[derive(Parser)]
#[command(
    version,
    about = "Processor-in-the-loop run of the controller under qemu-system-arm"
)]
struct Args {
    /// The firmware ELF (examples/embedded/c).
    #[arg(long)]
    firmware: PathBuf,
    /// QEMU machine: mps2-an500 (Cortex-M7) or mps2-an386 (Cortex-M4).
    #[arg(long, default_value = "mps2-an500")]
    machine: String,
    #[arg(long, default_value = "qemu-system-arm")]
    qemu: String,
    /// -icount shift: 2^shift ns of virtual time per instruction.
    #[arg(long, default_value_t = 7)]
    icount_shift: u32,
    /// Control laws: aftc, pid, afftc (repeatable; default all three).
    #[arg(long = "law")]
    laws: Vec<String>,
    /// Scenarios: `paper` or `campaign:<seed>:<index>` (repeatable; default paper).
    #[arg(long = "scenario")]
    scenarios: Vec<String>,
    /// Run length of every scenario, s.
    #[arg(long, default_value_t = 2.0)]
    t_end: f64,
    /// Largest |Δe1| accepted, rad, for every law (default: see `default_tolerance`).
    #[arg(long)]
    tolerance: Option<f64>,
    /// Seconds to wait for any reply before calling it missing.
    #[arg(long, default_value_t = 30.0)]
    reply_timeout: f64,
    /// Test the link: flip one payload byte of SAMPLE frame K after its CRC is computed.
    #[arg(long, value_name = "K")]
    corrupt: Option<u32>,
    /// Test the link: leave SAMPLE frame K out (the next frame carries sequence number K+1).
    #[arg(long, value_name = "K")]
    skip: Option<u32>,
    /// Test the link: flip one byte of reply K as if the line had damaged it.
    #[arg(long, value_name = "K")]
    corrupt_reply: Option<u32>,
    /// Test the link: discard reply K as if it were lost.
    #[arg(long, value_name = "K")]
    drop_reply: Option<u32>,
    /// Test the link: append N zero bytes to the START frame's parameters.
    #[arg(long, value_name = "N", default_value_t = 0)]
    start_extra: usize,
    /// Append one JSON object per case (cost figures) to this file.
    #[arg(long)]
    report: Option<PathBuf>,
}

struct Hello {
    params_size: u32,
    diag_size: u32,
    /// SysTick ticks per instruction, from the two calibration loops.
    ticks_per_insn: f64,
    /// Ticks of a window around zero instructions (the two SysTick reads).
    overhead_ticks: f64,
    version: String,
}

fn parse_hello(f: &frame::Frame) -> Result<Hello, String> {
    if f.kind != frame::HELLO || f.payload.len() < 28 {
        return Err(format!("expected HELLO, got frame type 0x{:02x}", f.kind));
    }
    let p = &f.payload;
    if u32_at(p, 0) != frame::VERSION {
        return Err(format!(
            "firmware speaks protocol {}, this host {}",
            u32_at(p, 0),
            frame::VERSION
        ));
    }
    let (n1, t1, n2, t2) = (u32_at(p, 12), u32_at(p, 16), u32_at(p, 20), u32_at(p, 24));
    let ticks_per_insn = (t2 as f64 - t1 as f64) / (2.0 * (n2 as f64 - n1 as f64));
    if ticks_per_insn.is_nan() || ticks_per_insn <= 0.0 {
        return Err("the SysTick does not advance (run qemu with -icount)".into());
    }
    let version = String::from_utf8_lossy(&p[28..])
        .trim_end_matches('\0')
        .to_string();
    Ok(Hello {
        params_size: u32_at(p, 4),
        diag_size: u32_at(p, 8),
        ticks_per_insn,
        overhead_ticks: t1 as f64 - 2.0 * n1 as f64 * ticks_per_insn,
        version,
    })
}

/// Refuses a firmware whose C structs differ in size from this host's: its START frame would
/// be misread.
fn check_sizes(hello: &Hello) -> Result<(), String> {
    let params = std::mem::size_of::<CrfControllerParams>();
    let diag = std::mem::size_of::<crf::capi::CrfDiagnostics>();
    if hello.params_size as usize != params || hello.diag_size as usize != diag {
        return Err(format!(
            "struct sizes differ: firmware sizeof(CrfControllerParams) = {}, sizeof(CrfDiagnostics) = {}; host {params} and {diag}",
            hello.params_size, hello.diag_size
        ));
    }
    Ok(())
}

/// A firmware ERROR or FAULT frame as a message; anything else is `None`.
fn firmware_failure(f: &frame::Frame) -> Option<String> {
    let p = &f.payload;
    match f.kind {
        frame::ERROR if p.len() >= 12 => Some(format!(
            "firmware reports {} (code {}): expected seq {}, received seq {}: {}",
            frame::error_name(u32_at(p, 0)),
            u32_at(p, 0),
            u32_at(p, 4),
            u32_at(p, 8),
            String::from_utf8_lossy(&p[12..])
        )),
        frame::FAULT if p.len() >= 40 => Some(format!(
            "firmware HardFault at pc 0x{:08x} (lr 0x{:08x}, CFSR 0x{:08x}, HFSR 0x{:08x})",
            u32_at(p, 24),
            u32_at(p, 20),
            u32_at(p, 32),
            u32_at(p, 36)
        )),
        frame::ERROR | frame::FAULT => Some("firmware reports a failure (short frame)".into()),
        _ => None,
    }
}

fn expect(f: frame::Frame, kind: u8, seq: u32, what: &str) -> Result<frame::Frame, String> {
    if let Some(m) = firmware_failure(&f) {
        return Err(m);
    }
    if f.kind != kind {
        return Err(format!("{what}: unexpected frame type 0x{:02x}", f.kind));
    }
    if f.seq != seq {
        return Err(format!(
            "{what}: reply carries seq {}, expected {seq}: a reply is missing",
            f.seq
        ));
    }
    Ok(f)
}

fn scenario(name: &str, t_end: f64, law: Algorithm) -> Result<Scenario, String> {
    if name == "paper" {
        let mut s = Scenario {
            t_end,
            ..Scenario::default()
        };
        s.controller.algorithm = law;
        return Ok(s);
    }
    let parts: Vec<&str> = name.split(':').collect();
    match parts.as_slice() {
        ["campaign", seed, index] => {
            let seed: u64 = seed.parse().map_err(|_| format!("bad seed in {name}"))?;
            let index: u64 = index.parse().map_err(|_| format!("bad index in {name}"))?;
            Ok(Draw::new(seed, index, t_end).scenario(seed, t_end, law))
        }
        _ => Err(format!(
            "unknown scenario {name}: paper or campaign:<seed>:<index>"
        )),
    }
}

#[derive(Default)]
struct Outcome {
    samples: usize,
    max_de1: f64,
    ticks: Vec<u32>,
    /// Stack high-water mark of the samples, bytes: the whole stack; below the main loop.
    stack_total: u32,
    stack_controller: u32,
    /// Stack high-water mark of `crf_controller_create` (the whole stack), bytes.
    stack_create: u32,
}

fn run_case(args: &Args, law: Algorithm, name: &str) -> Result<(Outcome, Hello), String> {
    let s = scenario(name, args.t_end, law)?;
    s.validate().map_err(|e| format!("scenario: {e}"))?;
    let mut reference = Vec::new();
    crf::sim::run(&s, |row| reference.push(row.control.e1)).map_err(|e| e.to_string())?;

    let timeout = Duration::from_secs_f64(args.reply_timeout);
    let mut link = Link::start(
        &args.qemu,
        &args.machine,
        &args.firmware,
        args.icount_shift,
        timeout,
    )?;
    let hello = parse_hello(&link.receive("HELLO frame")?)?;
    let params = CrfControllerParams::from(&s.controller);
    let bytes = layout::c_bytes(&params).map_err(|e| e.to_string())?;
    if bytes.len() != std::mem::size_of::<CrfControllerParams>() {
        return Err(format!(
            "CrfControllerParams written as {} bytes, the struct has {}",
            bytes.len(),
            std::mem::size_of::<CrfControllerParams>()
        ));
    }
    check_sizes(&hello)?;
    let mut bytes = bytes;
    bytes.resize(bytes.len() + args.start_extra, 0);
    link.send(&frame::encode(frame::START, 0, &bytes))?;
    let ready = expect(link.receive("READY frame")?, frame::READY, 0, "READY")?;
    let status = u32_at(&ready.payload, 0) as i32;
    if status != 0 {
        return Err(format!(
            "crf_controller_create on the target: {} ({})",
            crf::capi::CrfStatus::from_value(status).map_or("CRF_UNKNOWN_STATUS", |s| s.c_name()),
            String::from_utf8_lossy(&ready.payload[4..])
        ));
    }

    let mut plant = Plant::new(s.plant).map_err(|e| e.to_string())?;
    let mut out = Outcome::default();
    let mut seq = 0u32;
    for (k, (t, h)) in s.steps().enumerate() {
        let k32 = k as u32;
        if args.skip == Some(k32) {
            seq += 1;
        }
        let (q, q_dot) = (plant.q(), plant.q_dot());
        let mut payload = Vec::with_capacity(48);
        for v in [t, h.unwrap_or(0.0), q[0], q[1], q_dot[0], q_dot[1]] {
            payload.extend_from_slice(&v.to_le_bytes());
        }
        let mut f = frame::encode(frame::SAMPLE, seq, &payload);
        if args.corrupt == Some(k32) {
            f[frame::HEADER + 3] ^= 0x40;
        }
        link.send(&f)?;
        let what = format!("reply to sample {k}");
        let mut raw = link.receive_raw(&what)?;
        if args.drop_reply == Some(k32) {
            raw = link.receive_raw(&what)?;
        }
        if args.corrupt_reply == Some(k32) {
            raw[frame::HEADER + 1] ^= 0x40;
        }
        let reply = frame::decode(&raw).map_err(|d| format!("{what}: {d}"))?;
        let reply = expect(reply, frame::OUTPUT, seq, &what)?;
        let p = &reply.payload;
        let u = Vector2::new(f64_at(p, 0), f64_at(p, 8));
        let e1 = Vector2::new(f64_at(p, 16), f64_at(p, 24));
        let want = reference
            .get(k)
            .ok_or_else(|| format!("the host run stopped before sample {k}"))?;
        // A NaN difference is kept: nothing compares above it.
        for d in (e1 - want).abs().iter() {
            if d.is_nan() || *d > out.max_de1 {
                out.max_de1 = *d;
            }
        }
        out.ticks.push(u32_at(p, 32));
        out.samples += 1;
        if let Some(h) = h {
            plant.step(t, h, u);
        }
        seq += 1;
    }
    link.send(&frame::encode(frame::END, seq, &[]))?;
    let done = expect(link.receive("DONE frame")?, frame::DONE, seq, "DONE")?;
    out.stack_total = u32_at(&done.payload, 0);
    out.stack_controller = u32_at(&done.payload, 4);
    out.stack_create = u32_at(&done.payload, 8);
    let code = link.finish()?;
    if code != 0 {
        return Err(format!("the firmware exited with status {code}"));
    }
    Ok((out, hello))
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// AFTC and PID must agree with the host to 1e-12 rad. AFFTC's closed loop amplifies a one-ulp
/// difference of `exp` (libm on the target, the C library on the host) about tenfold every
/// 8 ms once it appears (t = 1.87 s in the paper scenario), so it is held to 1e-9 over 2 s
/// (docs/embedded.md §5).
fn default_tolerance(law: Algorithm) -> f64 {
    match law {
        Algorithm::Afftc => 1e-9,
        _ => 1e-12,
    }
}

fn law_name(law: Algorithm) -> String {
    law.name().to_ascii_lowercase()
}

/// Flash (.text, .ARM.exidx, .data), static RAM (.data, .bss) and the reserved stack (.stack)
/// of the ELF, in bytes, from `arm-none-eabi-size -A`, when it is there.
fn elf_size(path: &std::path::Path) -> Option<[u64; 3]> {
    let out = std::process::Command::new("arm-none-eabi-size")
        .arg("-A")
        .arg(path)
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let mut sizes = std::collections::HashMap::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let mut w = line.split_whitespace();
        if let (Some(name), Some(size)) = (w.next(), w.next().and_then(|x| x.parse::<u64>().ok())) {
            sizes.insert(name.to_string(), size);
        }
    }
    let s = |name: &str| sizes.get(name).copied().unwrap_or(0);
    Some([
        s(".text") + s(".ARM.exidx") + s(".data"),
        s(".data") + s(".bss"),
        s(".stack"),
    ])
}

/// Prints the case's line (and writes its figures to --report); false when the case fails.
fn report(
    args: &Args,
    law: Algorithm,
    name: &str,
    out: &Outcome,
    hello: &Hello,
    size: Option<[u64; 3]>,
    wall: Duration,
) -> bool {
    let mut ok = true;
    println!(
        "PIL {} {name}: max |Δe1| = {:.3e} rad over {} samples",
        law_name(law),
        out.max_de1,
        out.samples
    );
    let max_ticks = out.ticks.iter().copied().max().unwrap_or(0);
    let mut insns: Vec<f64> = out
        .ticks
        .iter()
        .map(|&t| (t as f64 - hello.overhead_ticks) / hello.ticks_per_insn)
        .collect();
    let insn_max = insns.iter().copied().fold(0.0, f64::max);
    let insn_median = median(&mut insns);
    // Half the 24-bit range: a window that long may have wrapped the counter.
    if max_ticks >= 1 << 23 {
        eprintln!(
            "crf-pil: a controller call took {max_ticks} SysTick ticks, too close to 2^24: lower --icount-shift"
        );
        ok = false;
    }
    // NaN fails too.
    let tolerance = args.tolerance.unwrap_or(default_tolerance(law));
    if out.max_de1.is_nan() || out.max_de1 > tolerance {
        eprintln!(
            "crf-pil: {} {name}: |Δe1| above the tolerance {tolerance:e} rad",
            law_name(law),
        );
        ok = false;
    }
    if let Some(path) = &args.report {
        let [flash, ram, stack_reserved] = size.unwrap_or([0; 3]);
        let line = format!(
            "{{\"law\": \"{}\", \"scenario\": \"{name}\", \"machine\": \"{}\", \"icount_shift\": {}, \"version\": \"{}\", \"t_end\": {}, \"samples\": {}, \"max_de1\": {:e}, \"ticks_per_insn\": {}, \"overhead_ticks\": {}, \"insn_median\": {}, \"insn_max\": {}, \"max_ticks\": {max_ticks}, \"stack_total\": {}, \"stack_controller\": {}, \"stack_create\": {}, \"flash\": {flash}, \"ram\": {ram}, \"stack_reserved\": {stack_reserved}, \"wall_s\": {:.3}}}\n",
            law_name(law),
            args.machine,
            args.icount_shift,
            hello.version,
            args.t_end,
            out.samples,
            out.max_de1,
            hello.ticks_per_insn,
            hello.overhead_ticks,
            insn_median,
            insn_max,
            out.stack_total,
            out.stack_controller,
            out.stack_create,
            wall.as_secs_f64()
        );
        let written = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .and_then(|mut f| f.write_all(line.as_bytes()));
        if let Err(e) = written {
            eprintln!("crf-pil: {}: {e}", path.display());
            ok = false;
        }
    }
    ok
}

fn main() -> ExitCode {
    let args = Args::parse();
    let laws: Vec<Algorithm> = if args.laws.is_empty() {
        Algorithm::ALL.to_vec()
    } else {
        let mut v = Vec::new();
        for l in &args.laws {
            match Algorithm::from_name(l) {
                Some(a) => v.push(a),
                None => {
                    eprintln!("crf-pil: unknown law {l}: aftc, pid or afftc");
                    return ExitCode::from(2);
                }
            }
        }
        v
    };
    let scenarios = if args.scenarios.is_empty() {
        vec!["paper".to_string()]
    } else {
        args.scenarios.clone()
    };
    let size = elf_size(&args.firmware);
    let cases: Vec<(Algorithm, &String)> = scenarios
        .iter()
        .flat_map(|name| laws.iter().map(move |&law| (law, name)))
        .collect();
    // One qemu per case, all at once: a run waits on the UART (one byte per QEMU main-loop
    // iteration) far more than it computes, so they overlap well even on few cores.
    let results: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = cases
            .iter()
            .map(|&(law, name)| {
                let args = &args;
                scope.spawn(move || {
                    let started = Instant::now();
                    (run_case(args, law, name), started.elapsed())
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a case's thread panicked"))
            .collect()
    });
    let mut failed = false;
    for ((law, name), (result, wall)) in cases.iter().zip(results) {
        let law = *law;
        match result {
            Ok((out, hello)) => {
                if !report(&args, law, name, &out, &hello, size, wall) {
                    failed = true;
                }
            }
            Err(e) => {
                eprintln!("crf-pil: {} {name}: {e}", law_name(law));
                failed = true;
            }
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hello(params_size: usize, diag_size: usize) -> Hello {
        Hello {
            params_size: params_size as u32,
            diag_size: diag_size as u32,
            ticks_per_insn: 3.2,
            overhead_ticks: 3.0,
            version: String::new(),
        }
    }

    #[test]
    fn a_firmware_with_other_struct_sizes_is_refused() {
        let p = std::mem::size_of::<CrfControllerParams>();
        let d = std::mem::size_of::<crf::capi::CrfDiagnostics>();
        assert_eq!(check_sizes(&hello(p, d)), Ok(()));
        for (pp, dd) in [(p + 8, d), (p - 4, d), (p, d + 8)] {
            let e = check_sizes(&hello(pp, dd)).unwrap_err();
            assert!(e.starts_with("struct sizes differ"), "{e}");
        }
    }
}
