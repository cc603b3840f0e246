//! The child process and its two pipes: one JSON object per line each way,
//! every wait bounded by a timeout.
//!
//! A writer thread owns the child's stdin (so a child that stops reading
//! cannot block paperpath: the wait for its answer times out instead) and a
//! reader thread owns its stdout; stderr is inherited, so the planner's own
//! diagnostics reach the user. On Unix the child runs in a process group of
//! its own, and closing the link kills the whole group: the shell forks the
//! planner rather than exec'ing it, and a planner left running would keep
//! paperpath's stderr open. A line longer than [`MAX_LINE`] bytes, or not
//! UTF-8, ends the link with a message naming it.

use serde_json::Value;
use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::time::{Duration, Instant};

/// Longest answer line read, bytes (16 MiB).
const MAX_LINE: u64 = 16 << 20;

/// A line from the child, or why reading stopped.
type Line = Result<String, String>;

/// A running external planner.
pub(super) struct Link {
    child: Child,
    to_child: Option<Sender<String>>,
    from_child: Receiver<Line>,
    timeout: Duration,
}

impl Link {
    /// Starts `command` through the platform shell (`sh -c` / `cmd /C`).
    pub(super) fn spawn(command: &str, timeout: Duration) -> Result<Link, String> {
        let mut shell = if cfg!(windows) {
            let mut c = Command::new("cmd");
            c.arg("/C");
            c
        } else {
            let mut c = Command::new("sh");
            c.arg("-c");
            #[cfg(unix)]
            std::os::unix::process::CommandExt::process_group(&mut c, 0);
            c
        };
        let mut child = shell
            .arg(command)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| format!("cannot start it: {e}"))?;
        let (Some(mut stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
            let _ = child.kill();
            let _ = child.wait();
            return Err("cannot open its stdin and stdout".into());
        };
        let (to_child, lines) = mpsc::channel::<String>();
        std::thread::spawn(move || {
            for line in lines {
                if writeln!(stdin, "{line}")
                    .and_then(|()| stdin.flush())
                    .is_err()
                {
                    break;
                }
            }
        });
        let (tx, from_child) = mpsc::channel();
        std::thread::spawn(move || read_lines(BufReader::new(stdout), &tx));
        Ok(Link {
            child,
            to_child: Some(to_child),
            from_child,
            timeout,
        })
    }

    /// Sends one message (a line). Failures show up as a missing answer.
    pub(super) fn send(&self, message: &Value) {
        if let Some(tx) = &self.to_child {
            let _ = tx.send(message.to_string());
        }
    }

    /// The next non-blank line, parsed; `what` names the request it answers.
    pub(super) fn receive(&mut self, what: &str) -> Result<Value, String> {
        let deadline = Instant::now() + self.timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.from_child.recv_timeout(left) {
                Ok(Err(why)) => return Err(format!("its answer to {what} is {why}")),
                Ok(Ok(line)) if line.trim().is_empty() => continue,
                Ok(Ok(line)) => {
                    return serde_json::from_str(&line).map_err(|e| {
                        format!("its answer to {what} is not JSON ({e}): {}", clip(&line))
                    });
                }
                Err(RecvTimeoutError::Timeout) => {
                    return Err(format!(
                        "no answer to {what} within {:.1} s",
                        self.timeout.as_secs_f64()
                    ));
                }
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(format!(
                        "it exited{} before answering {what}",
                        self.status()
                    ));
                }
            }
        }
    }

    /// How the child ended (waits up to a second for it), for messages.
    fn status(&mut self) -> String {
        let until = Instant::now() + Duration::from_secs(1);
        loop {
            match self.child.try_wait() {
                Ok(Some(s)) => {
                    return match s.code() {
                        Some(c) => format!(" with status {c}"),
                        None => " on a signal".into(),
                    };
                }
                Ok(None) if Instant::now() < until => {
                    std::thread::sleep(Duration::from_millis(10));
                }
                _ => return String::new(),
            }
        }
    }

    /// Closes its stdin, gives it `grace` to exit, then kills it and, on
    /// Unix, every process left in its group.
    pub(super) fn close(&mut self, grace: Duration) {
        self.to_child = None;
        let until = Instant::now() + grace;
        while Instant::now() < until {
            if let Ok(Some(_)) = self.child.try_wait() {
                break;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        self.kill_group();
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// Kills the child's process group (Unix, with the system's `kill`, as
    /// the project has no unsafe code; elsewhere only the child).
    fn kill_group(&self) {
        if cfg!(unix) {
            let _ = Command::new("kill")
                .args(["-KILL", "--", &format!("-{}", self.child.id())])
                .stdin(Stdio::null())
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status();
        }
    }
}

impl Drop for Link {
    fn drop(&mut self) {
        self.close(Duration::from_secs(1));
    }
}

/// Sends each line of `reader` (without its newline) until it ends, a line
/// runs past [`MAX_LINE`] bytes or is not UTF-8 (then the reason), or the
/// receiver is gone.
fn read_lines(mut reader: impl BufRead, tx: &Sender<Line>) {
    loop {
        let mut buf = Vec::new();
        match (&mut reader).take(MAX_LINE + 1).read_until(b'\n', &mut buf) {
            Ok(0) | Err(_) => return,
            Ok(_) => {}
        }
        if buf.len() as u64 > MAX_LINE {
            let _ = tx.send(Err(format!("a line of more than {} MiB", MAX_LINE >> 20)));
            return;
        }
        if buf.last() == Some(&b'\n') {
            buf.pop();
        }
        if buf.last() == Some(&b'\r') {
            buf.pop();
        }
        let line = String::from_utf8(buf).map_err(|e| format!("not UTF-8 ({e})"));
        let stop = line.is_err();
        if tx.send(line).is_err() || stop {
            return;
        }
    }
}

/// At most 200 characters of `line`, for error messages.
pub(super) fn clip(line: &str) -> String {
    match line.char_indices().nth(200) {
        Some((at, _)) => format!("{}…", &line[..at]),
        None => line.to_string(),
    }
}
