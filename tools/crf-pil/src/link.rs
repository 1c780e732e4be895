//! qemu-system-arm running the PIL firmware, its UART0 on qemu's stdin and stdout.

use std::io::{Read, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

use crate::frame::{self, Frame, HEADER};

pub struct Link {
    child: Child,
    stdin: Option<ChildStdin>,
    bytes: Receiver<Vec<u8>>,
    pending: Vec<u8>,
    timeout: Duration,
}

impl Link {
    /// Starts `machine` with the firmware. `-icount shift` makes the virtual clock, and so the
    /// SysTick, advance 2^shift ns per instruction; `-serial stdio` without `-nographic` keeps
    /// qemu's monitor off the byte stream (no Ctrl-A escapes in binary frames).
    pub fn start(
        qemu: &str,
        machine: &str,
        firmware: &Path,
        icount_shift: u32,
        timeout: Duration,
    ) -> Result<Link, String> {
        let mut child = Command::new(qemu)
            .args(["-M", machine, "-display", "none", "-monitor", "none"])
            .args(["-serial", "stdio"])
            .args(["-semihosting-config", "enable=on,target=native"])
            .args(["-icount", &format!("shift={icount_shift}")])
            .arg("-kernel")
            .arg(firmware)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| format!("cannot start {qemu}: {e}"))?;
        let stdin = child.stdin.take().expect("piped");
        let mut stdout = child.stdout.take().expect("piped");
        let (tx, bytes) = channel();
        std::thread::spawn(move || {
            let mut buf = [0u8; 4096];
            while let Ok(n) = stdout.read(&mut buf) {
                if n == 0 || tx.send(buf[..n].to_vec()).is_err() {
                    break;
                }
            }
        });
        Ok(Link {
            child,
            stdin: Some(stdin),
            bytes,
            pending: Vec::new(),
            timeout,
        })
    }

    pub fn send(&mut self, bytes: &[u8]) -> Result<(), String> {
        let stdin = self.stdin.as_mut().expect("open until finish");
        stdin
            .write_all(bytes)
            .and_then(|()| stdin.flush())
            .map_err(|e| format!("writing to qemu: {e}"))
    }

    fn fill(&mut self, n: usize, deadline: Instant, what: &str) -> Result<(), String> {
        while self.pending.len() < n {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.bytes.recv_timeout(left) {
                Ok(chunk) => self.pending.extend_from_slice(&chunk),
                Err(RecvTimeoutError::Timeout) => {
                    return Err(format!(
                        "no {what} within {:.1} s: reply missing",
                        self.timeout.as_secs_f64()
                    ));
                }
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(format!(
                        "qemu closed the UART before the {what} ({})",
                        self.exit_status()
                    ));
                }
            }
        }
        Ok(())
    }

    /// The next whole frame's bytes (header, payload, CRC), unchecked beyond the header.
    pub fn receive_raw(&mut self, what: &str) -> Result<Vec<u8>, String> {
        let deadline = Instant::now() + self.timeout;
        self.fill(HEADER, deadline, what)?;
        let header: [u8; HEADER] = self.pending[..HEADER].try_into().unwrap();
        let len = frame::payload_len(&header).map_err(|d| format!("{what}: {d}"))?;
        self.fill(HEADER + len + 4, deadline, what)?;
        Ok(self.pending.drain(..HEADER + len + 4).collect())
    }

    pub fn receive(&mut self, what: &str) -> Result<Frame, String> {
        let raw = self.receive_raw(what)?;
        frame::decode(&raw).map_err(|d| format!("{what}: {d}"))
    }

    fn exit_status(&mut self) -> String {
        match self.child.wait() {
            Ok(s) => format!("qemu {s}"),
            Err(e) => format!("qemu: {e}"),
        }
    }

    /// Waits for qemu to end (the firmware's semihosting exit); its exit code.
    pub fn finish(mut self) -> Result<i32, String> {
        drop(self.stdin.take());
        let deadline = Instant::now() + self.timeout;
        loop {
            match self.child.try_wait() {
                Ok(Some(s)) => return Ok(s.code().unwrap_or(-1)),
                Ok(None) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(5))
                }
                Ok(None) => {
                    let _ = self.child.kill();
                    return Err("qemu did not exit after the END frame".into());
                }
                Err(e) => return Err(format!("qemu: {e}")),
            }
        }
    }
}

impl Drop for Link {
    fn drop(&mut self) {
        // A run that failed midway leaves qemu polling its UART; it is this process's child.
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}
