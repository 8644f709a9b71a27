//! A writer whose `write(2)` calls run in a thread of their own.
//!
//! The stages of `obj2mog | mog2rad` each spend a fifth of their time in
//! the kernel, copying into the pipe or the output file, and obj2mog writes
//! a chunk of faces in one burst larger than the pipe holds. With the
//! system calls in a second thread the stage goes on reading and
//! converting while its last output is still being written, and the two
//! stages overlap on two cores instead of taking turns.

use std::io::{self, Write};
use std::sync::mpsc::{self, Receiver, SyncSender};
use std::thread::{self, JoinHandle};

/// Buffers of this many bytes go to the writing thread.
pub const BACKGROUND_BYTES: usize = 1 << 18;

/// Buffers queued for the thread at most: 2 MiB in flight, which holds
/// one of obj2mog's bursts.
const QUEUED: usize = 8;

/// Writes to `W` from a thread of its own, in buffers of
/// [`BACKGROUND_BYTES`]. A write error ends the thread and comes back
/// from the next `write` or from [`Background::finish`]. Dropped without
/// `finish`, it writes what it holds and waits for the thread, as a
/// `BufWriter` does, and ignores errors.
pub struct Background<W: Write + Send + 'static> {
    buf: Vec<u8>,
    to_thread: Option<SyncSender<Vec<u8>>>,
    /// Buffers written, sent back for reuse.
    spare: Receiver<Vec<u8>>,
    thread: Option<JoinHandle<io::Result<W>>>,
}

impl<W: Write + Send + 'static> Background<W> {
    /// Starts the writing thread over `out`.
    pub fn new(out: W) -> io::Result<Background<W>> {
        let (to_thread, queue) = mpsc::sync_channel::<Vec<u8>>(QUEUED);
        let (give_back, spare) = mpsc::channel();
        let thread = thread::Builder::new()
            .name("writer".into())
            .spawn(move || {
                let mut out = out;
                for b in queue {
                    out.write_all(&b)?;
                    // The main thread may have finished: nothing to reuse then.
                    let _ = give_back.send(b);
                }
                out.flush()?;
                Ok(out)
            })?;
        Ok(Background {
            buf: Vec::with_capacity(BACKGROUND_BYTES),
            to_thread: Some(to_thread),
            spare,
            thread: Some(thread),
        })
    }

    /// Sends the buffer to the thread; its error if it has stopped.
    fn send(&mut self) -> io::Result<()> {
        if self.buf.is_empty() {
            return Ok(());
        }
        let mut next = self
            .spare
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(BACKGROUND_BYTES));
        next.clear();
        let full = std::mem::replace(&mut self.buf, next);
        let stopped = match &self.to_thread {
            Some(tx) => tx.send(full).is_err(),
            None => true,
        };
        if stopped {
            // The thread ended on an error: say which.
            return Err(self
                .join()
                .err()
                .unwrap_or_else(|| io::Error::other("the writing thread stopped")));
        }
        Ok(())
    }

    /// Stops the thread and returns what it returned.
    fn join(&mut self) -> io::Result<W> {
        self.to_thread = None;
        match self.thread.take() {
            Some(t) => t
                .join()
                .unwrap_or_else(|_| Err(io::Error::other("the writing thread panicked"))),
            None => Err(io::Error::other("the writing thread has already stopped")),
        }
    }

    /// Writes everything, waits for the thread and returns the output
    /// (flushed), or the first write error.
    pub fn finish(mut self) -> io::Result<W> {
        self.send()?;
        self.join()
    }
}

impl<W: Write + Send + 'static> Write for Background<W> {
    fn write(&mut self, b: &[u8]) -> io::Result<usize> {
        self.buf.extend_from_slice(b);
        if self.buf.len() >= BACKGROUND_BYTES {
            self.send()?;
        }
        Ok(b.len())
    }

    /// Hands what is buffered to the thread (it is written soon after,
    /// not before this returns).
    fn flush(&mut self) -> io::Result<()> {
        self.send()
    }
}

impl<W: Write + Send + 'static> Drop for Background<W> {
    fn drop(&mut self) {
        if self.thread.is_some() {
            let _ = self.send();
            let _ = self.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    /// A sink shared with the test, failing after `fail_after` bytes.
    #[derive(Clone)]
    struct Shared {
        got: Arc<Mutex<Vec<u8>>>,
        fail_after: usize,
    }

    impl Write for Shared {
        fn write(&mut self, b: &[u8]) -> io::Result<usize> {
            let mut g = self.got.lock().unwrap();
            if g.len() + b.len() > self.fail_after {
                return Err(io::Error::new(io::ErrorKind::BrokenPipe, "closed"));
            }
            g.extend_from_slice(b);
            Ok(b.len())
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    fn bytes(n: usize) -> Vec<u8> {
        (0..n).map(|i| (i * 7 + i / 251) as u8).collect()
    }

    #[test]
    fn everything_arrives_in_order() {
        let s = Shared {
            got: Arc::default(),
            fail_after: usize::MAX,
        };
        let mut w = Background::new(s.clone()).unwrap();
        let data = bytes(5 * BACKGROUND_BYTES + 12345);
        for piece in data.chunks(1000 + 17) {
            w.write_all(piece).unwrap();
        }
        w.finish().unwrap();
        assert_eq!(*s.got.lock().unwrap(), data);
    }

    #[test]
    fn a_drop_writes_what_is_held() {
        let s = Shared {
            got: Arc::default(),
            fail_after: usize::MAX,
        };
        {
            let mut w = Background::new(s.clone()).unwrap();
            w.write_all(b"held back").unwrap();
        }
        assert_eq!(*s.got.lock().unwrap(), b"held back");
    }

    #[test]
    fn a_write_error_comes_back() {
        let s = Shared {
            got: Arc::default(),
            fail_after: BACKGROUND_BYTES,
        };
        let mut w = Background::new(s.clone()).unwrap();
        let data = bytes(20 * BACKGROUND_BYTES);
        let mut err = None;
        for piece in data.chunks(4096) {
            if let Err(e) = w.write_all(piece) {
                err = Some(e);
                break;
            }
        }
        let e = match err {
            Some(e) => e,
            None => w.finish().err().expect("the sink failed"),
        };
        assert_eq!(e.kind(), io::ErrorKind::BrokenPipe);
        assert_eq!(s.got.lock().unwrap().len(), BACKGROUND_BYTES);
    }
}
