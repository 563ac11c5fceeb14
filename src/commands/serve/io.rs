//! The service's threads around the planning one: the reader parses stdin's lines into the
//! [`Queue`] (a newer head update replacing the queued ones, see [`Queue::push`]), the writer
//! owns stdout and writes the answers sent to it down a channel, so that a slow client never
//! blocks planning.

use std::collections::VecDeque;
use std::io::{BufRead, Read, Write};
use std::sync::mpsc::{Receiver, Sender};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;

use super::parse::{parse, Parsed, MAX_LINE};
use super::protocol::{Id, Request};

/// What the planning thread takes from the queue.
#[derive(Debug)]
pub enum Item {
    /// A line read (a request or why it is not one).
    Line(Parsed),
    /// A head update replaced before it was started by the newer one on line `by_line`.
    Superseded { id: Option<Id>, by_line: usize },
    /// End of input.
    End,
    /// Reading stdin failed.
    ReadError(std::io::Error),
}

/// The requests read and not yet started, in input order.
#[derive(Default)]
pub struct Queue {
    items: Mutex<VecDeque<Item>>,
    ready: Condvar,
}

impl Queue {
    /// Appends `item`. A head update first replaces every queued head update (not yet started)
    /// by [`Item::Superseded`] in its place, so that each still gets its answer in order and
    /// only the newest is decided.
    pub fn push(&self, item: Item) {
        let mut items = self.items.lock().unwrap_or_else(|e| e.into_inner());
        if let Item::Line(Parsed { line: by_line, request: Ok(Request::Head(_)), .. }) = &item {
            let by_line = *by_line;
            for slot in items.iter_mut() {
                if let Item::Line(Parsed { id, request: Ok(Request::Head(_)), .. }) = slot {
                    *slot = Item::Superseded { id: id.take(), by_line };
                }
            }
        }
        items.push_back(item);
        self.ready.notify_one();
    }

    /// The oldest item, waiting for one.
    pub fn pop(&self) -> Item {
        let mut items = self.items.lock().unwrap_or_else(|e| e.into_inner());
        loop {
            if let Some(item) = items.pop_front() {
                return item;
            }
            items = self.ready.wait(items).unwrap_or_else(|e| e.into_inner());
        }
    }
}

/// Starts the reader of `input`: each line parsed into `queue`, then [`Item::End`] (or
/// [`Item::ReadError`]).
pub fn spawn_reader(input: impl Read + Send + 'static, queue: Arc<Queue>) -> std::io::Result<JoinHandle<()>> {
    std::thread::Builder::new().name("serve-reader".into()).spawn(move || {
        let mut input = std::io::BufReader::new(input);
        let mut line = 0;
        loop {
            let mut bytes = Vec::new();
            match read_line(&mut input, &mut bytes) {
                Ok(None) => {
                    queue.push(Item::End);
                    return;
                }
                Ok(Some(too_long)) => {
                    line += 1;
                    queue.push(Item::Line(parse(line, &bytes, too_long)));
                }
                Err(e) => {
                    queue.push(Item::ReadError(e));
                    return;
                }
            }
        }
    })
}

/// Reads one line into `bytes` (without its `\n` or `\r\n`), keeping at most [`MAX_LINE`]
/// bytes of it: `Some(too_long)`, or `None` at the end of input.
fn read_line(input: &mut impl BufRead, bytes: &mut Vec<u8>) -> std::io::Result<Option<bool>> {
    let mut too_long = false;
    let mut any = false;
    loop {
        let buf = match input.fill_buf() {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if buf.is_empty() {
            break;
        }
        any = true;
        let (chunk, done) = match buf.iter().position(|&b| b == b'\n') {
            Some(i) => (&buf[..i], Some(i + 1)),
            None => (buf, None),
        };
        let room = MAX_LINE.saturating_sub(bytes.len());
        if chunk.len() > room {
            too_long = true;
        }
        bytes.extend_from_slice(&chunk[..chunk.len().min(room)]);
        let used = done.unwrap_or(buf.len());
        input.consume(used);
        if done.is_some() {
            if bytes.last() == Some(&b'\r') {
                bytes.pop();
            }
            return Ok(Some(too_long));
        }
    }
    Ok(any.then_some(too_long))
}

/// Starts the writer: every line received written to `output` and flushed; it ends when the
/// channel closes, or at the first write error (which it returns).
pub fn spawn_writer(
    mut output: impl Write + Send + 'static,
) -> std::io::Result<(Sender<String>, JoinHandle<std::io::Result<()>>)> {
    let (send, receive): (Sender<String>, Receiver<String>) = std::sync::mpsc::channel();
    let handle = std::thread::Builder::new().name("serve-writer".into()).spawn(move || {
        for line in receive {
            output.write_all(line.as_bytes())?;
            output.write_all(b"\n")?;
            output.flush()?;
        }
        Ok(())
    })?;
    Ok((send, handle))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_split_on_newlines_cut_when_too_long_and_end_without_one() {
        let mut long = vec![b'x'; MAX_LINE + 10];
        long.extend_from_slice(b"\nab\r\n\ncd");
        let mut input = std::io::Cursor::new(long);
        let mut b = Vec::new();
        assert_eq!(read_line(&mut input, &mut b).unwrap(), Some(true));
        assert_eq!(b.len(), MAX_LINE);
        let read = |input: &mut std::io::Cursor<Vec<u8>>| {
            let mut b = Vec::new();
            read_line(input, &mut b).unwrap().map(|t| (t, b))
        };
        assert_eq!(read(&mut input), Some((false, b"ab".to_vec())));
        assert_eq!(read(&mut input), Some((false, Vec::new())));
        assert_eq!(read(&mut input), Some((false, b"cd".to_vec())));
        assert_eq!(read(&mut input), None);
    }

    #[test]
    fn a_newer_head_update_supersedes_the_queued_ones_in_place() {
        let q = Queue::default();
        let head = |line: usize| {
            let text = format!(r#"{{"type":"head","id":{line},"t":0,"pose":[0,0,0,0,0,0]}}"#);
            Item::Line(parse(line, text.as_bytes(), false))
        };
        q.push(head(1));
        q.push(Item::Line(parse(2, br#"{"type":"confirm"}"#, false)));
        q.push(head(3));
        q.push(head(4));
        let got: Vec<String> = (0..4)
            .map(|_| match q.pop() {
                Item::Superseded { by_line, id } => format!("{id:?}>{by_line}"),
                Item::Line(p) => format!("{}:{}", p.line, p.request.map(|r| r.name()).unwrap_or("error")),
                other => format!("{other:?}"),
            })
            .collect();
        assert_eq!(got, ["Some(Integer(1))>3", "2:confirm", "Some(Integer(3))>4", "4:head"]);
    }
}
