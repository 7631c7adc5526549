//! The bounded queue between the dispatching thread and a subscription's reader. Unlike
//! `std::sync::mpsc`, its capacity can change while it is in use, mirroring LCM's own
//! per-subscription capacity; a full queue drops the newest message, as LCM does, or, when
//! asked to keep the newest (a reader that only wants the present, such as a team's vision),
//! the oldest.

use std::collections::VecDeque;
use std::sync::{Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

pub(crate) struct Queue<T> {
    state: Mutex<State<T>>,
    ready: Condvar,
}

struct State<T> {
    items: VecDeque<T>,
    /// 0 means unbounded.
    capacity: usize,
    /// A full queue drops its oldest item instead of the new one.
    keep_newest: bool,
}

impl<T> Queue<T> {
    pub(crate) fn new(capacity: usize) -> Self {
        Queue {
            state: Mutex::new(State {
                items: VecDeque::new(),
                capacity,
                keep_newest: false,
            }),
            ready: Condvar::new(),
        }
    }

    fn lock(&self) -> MutexGuard<'_, State<T>> {
        // A panic while holding this lock cannot leave the deque inconsistent, so a poisoned
        // lock is still usable.
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Appends an item; returns false when the queue was full and an item was dropped (the new
    /// one, or the oldest when the queue keeps the newest).
    pub(crate) fn push(&self, item: T) -> bool {
        let mut state = self.lock();
        let full = state.capacity != 0 && state.items.len() >= state.capacity;
        if full && !state.keep_newest {
            return false;
        }
        if full {
            state.items.pop_front();
        }
        state.items.push_back(item);
        drop(state);
        self.ready.notify_one();
        !full
    }

    pub(crate) fn try_pop(&self) -> Option<T> {
        self.lock().items.pop_front()
    }

    pub(crate) fn pop_timeout(&self, timeout: Duration) -> Option<T> {
        let deadline = Instant::now() + timeout;
        let mut state = self.lock();
        loop {
            if let Some(item) = state.items.pop_front() {
                return Some(item);
            }
            let now = Instant::now();
            if now >= deadline {
                return None;
            }
            state = match self.ready.wait_timeout(state, deadline - now) {
                Ok((guard, _)) => guard,
                Err(p) => p.into_inner().0,
            };
        }
    }

    pub(crate) fn set_capacity(&self, capacity: usize) {
        self.lock().capacity = capacity;
    }

    /// Bounds the queue at `capacity` (at least 1), dropping the oldest item when full.
    pub(crate) fn keep_newest(&self, capacity: usize) {
        let mut state = self.lock();
        state.capacity = capacity.max(1);
        state.keep_newest = true;
        while state.items.len() > state.capacity {
            state.items.pop_front();
        }
    }

    pub(crate) fn len(&self) -> usize {
        self.lock().items.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_queue_drops_newest_and_capacity_can_grow() {
        let q = Queue::new(2);
        assert!(q.push(1));
        assert!(q.push(2));
        assert!(!q.push(3));
        q.set_capacity(3);
        assert!(q.push(4));
        assert_eq!(q.try_pop(), Some(1));
        assert_eq!(q.try_pop(), Some(2));
        assert_eq!(q.try_pop(), Some(4));
        assert_eq!(q.pop_timeout(Duration::from_millis(5)), None);
    }

    #[test]
    fn a_queue_that_keeps_the_newest_drops_the_oldest() {
        let q = Queue::new(0);
        q.keep_newest(3);
        for i in 1..=3 {
            assert!(q.push(i));
        }
        assert!(!q.push(4), "a drop is reported");
        assert!(!q.push(5));
        assert_eq!(
            std::iter::from_fn(|| q.try_pop()).collect::<Vec<_>>(),
            [3, 4, 5]
        );
    }

    #[test]
    fn waiting_reader_wakes() {
        let q = std::sync::Arc::new(Queue::new(0));
        let q2 = q.clone();
        let t = std::thread::spawn(move || q2.pop_timeout(Duration::from_secs(5)));
        std::thread::sleep(Duration::from_millis(20));
        q.push(7);
        assert_eq!(t.join().unwrap(), Some(7));
    }
}
