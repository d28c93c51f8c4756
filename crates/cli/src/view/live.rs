//! The live view's feed: the chunks a running simulation has produced so far, kept whole, so
//! that a page that connects late still gets the run from its start, and every connection
//! waits for the next chunk without polling.

use std::sync::{Condvar, Mutex, PoisonError};

/// Chunks of JSON, appended by one producer, read by any number of connections.
#[derive(Debug, Default)]
pub struct LiveFeed {
    state: Mutex<FeedState>,
    grown: Condvar,
}

#[derive(Debug, Default)]
struct FeedState {
    chunks: Vec<String>,
    ended: bool,
}

impl LiveFeed {
    /// Appends a chunk and wakes every waiting connection.
    pub fn push(&self, chunk: String) {
        let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        state.chunks.push(chunk);
        self.grown.notify_all();
    }

    /// No more chunks will come.
    pub fn end(&self) {
        let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        state.ended = true;
        self.grown.notify_all();
    }

    /// Chunk `index`, waiting until it exists; `None` once the feed has ended without it.
    pub fn wait_for(&self, index: usize) -> Option<String> {
        let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        loop {
            if let Some(chunk) = state.chunks.get(index) {
                return Some(chunk.clone());
            }
            if state.ended {
                return None;
            }
            state = self
                .grown
                .wait(state)
                .unwrap_or_else(PoisonError::into_inner);
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;

    #[test]
    fn a_late_reader_gets_every_chunk_then_the_end() {
        let feed = Arc::new(LiveFeed::default());
        feed.push("a".into());
        let reader = {
            let feed = feed.clone();
            std::thread::spawn(move || {
                let mut got = Vec::new();
                while let Some(chunk) = feed.wait_for(got.len()) {
                    got.push(chunk);
                }
                got
            })
        };
        feed.push("b".into());
        feed.end();
        assert_eq!(reader.join().unwrap(), ["a", "b"]);
    }
}
