//! Delay rings: conductance increments waiting for their arrival step.
//!
//! `slots` slots (the largest delay in steps), each holding compact lists of events in the
//! order they were sent: plain synapses' table words (pool and weight index, 8 bytes; the
//! weight is looked up when the slot is consumed), and `(pool, increment)` pairs for the
//! increments that are not in the weight table (plasticity, or a network with too many
//! distinct weights). The two lists never reach the same pool (a class is plastic or not),
//! so keeping them apart does not change any sum. An increment with delay `d ≥ 1` sent during step `s`
//! goes into slot `(cur + d) mod slots`; in step `s + d`, after the pools have decayed,
//! [`Rings::consume_into`] adds that slot's events, in order, into the pools, and the slot is
//! empty again. Delay 0 goes straight into the pools (the step's slot is already consumed
//! when spikes are delivered). `slots` = the largest delay, so each slot is reused exactly
//! when it has been emptied.
//!
//! Sending an event is a sequential append, instead of a read–modify–write at a random place
//! of a `slots × pools` array; only the consuming step touches the pools (which the step has
//! just streamed through, so they are in cache) at random.
//!
//! Capacity: a slot's list can never hold more events than there are delayed synapses of its
//! kind (each one sends at most once per arrival step). When that bound is small, the list
//! is given it and can never fill. Otherwise a list holds `max(pools / 2, bound · 50 Hz · dt)`
//! events (enough for every neuron firing at 50 Hz on average) and the events beyond that go into a dense
//! overflow ring of `slots × pools` increments, allocated with the kernel, so that no step
//! ever allocates. A slot that overflowed adds its dense part first, then its list; which
//! events overflow depends only on the spec and the spike history, so the summation order,
//! and the result, are still reproducible bit for bit.

use crate::csr;

/// One kind of event list, `slots × cap`.
#[derive(Clone, Debug)]
struct Lists<T> {
    cap: usize,
    /// Events in each slot's list.
    len: Vec<usize>,
    ev: Vec<T>,
}

impl<T: Copy + Default> Lists<T> {
    fn new(slots: usize, bound: usize, width: usize, dt: f64) -> Lists<T> {
        // Enough for every neuron firing at 50 Hz on average (see the module docs).
        let hint = (bound as f64 * 50.0 * dt).ceil() as usize;
        let cap = if slots == 0 {
            0
        } else {
            bound.min((width / 2).max(hint).max(1))
        };
        Lists {
            cap,
            len: vec![0; slots],
            ev: vec![T::default(); slots * cap],
        }
    }

    fn bytes(&self) -> usize {
        std::mem::size_of_val(self.len.as_slice()) + std::mem::size_of_val(self.ev.as_slice())
    }
}

#[derive(Clone, Debug)]
pub(crate) struct Rings {
    /// Number of slots (the largest delay in steps; 0 when every delay is 0).
    pub(crate) slots: usize,
    /// Number of pools.
    pub(crate) width: usize,
    /// The slot consumed by the current step.
    pub(crate) cur: usize,
    /// Plain synapses' table words (see `csr::pack`).
    words: Lists<u64>,
    /// (pool, increment) pairs.
    pairs: Lists<(u32, f64)>,
    /// `slots × width` overflow increments (empty when no list can fill).
    overflow: Vec<f64>,
    /// Whether each slot has increments in `overflow`.
    spilled: Vec<bool>,
}

impl Rings {
    /// `words` and `pairs` are the numbers of delayed synapses whose events are table words
    /// and pairs (see the module docs).
    pub(crate) fn new(
        max_delay: usize,
        width: usize,
        words: usize,
        pairs: usize,
        dt: f64,
    ) -> Rings {
        let w = Lists::new(max_delay, words, width, dt);
        let p = Lists::new(max_delay, pairs, width, dt);
        let overflow = if w.cap < words || p.cap < pairs {
            vec![0.0; max_delay * width]
        } else {
            Vec::new()
        };
        Rings {
            slots: max_delay,
            width,
            cur: 0,
            words: w,
            pairs: p,
            overflow,
            spilled: vec![false; max_delay],
        }
    }

    /// Events a slot's word list holds.
    #[cfg(test)]
    pub(crate) fn word_capacity(&self) -> usize {
        self.words.cap
    }

    /// Rings whose lists hold `cap` events each (to exercise the overflow path).
    #[cfg(test)]
    pub(crate) fn with_capacity(max_delay: usize, width: usize, cap: usize) -> Rings {
        let mut r = Rings::new(max_delay, width, usize::MAX / 2, usize::MAX / 2, 0.0);
        r.words.cap = cap;
        r.pairs.cap = cap;
        r.words.ev = vec![0; max_delay * cap];
        r.pairs.ev = vec![(0, 0.0); max_delay * cap];
        r
    }

    /// Adds `w` to pool `target` arriving `d ≥ 1` steps from now.
    #[cfg(test)]
    pub(crate) fn push(&mut self, target: u32, d: usize, w: f64) {
        self.sender(&[]).push(target, d, w);
    }

    /// A view for sending many events: the buffers as local slices, so that a loop over
    /// synapses keeps them in registers. `weights` is the plain table's weight list.
    #[inline(always)]
    pub(crate) fn sender<'a>(&'a mut self, weights: &'a [f64]) -> Sender<'a> {
        Sender {
            cur: self.cur,
            slots: self.slots,
            width: self.width,
            w_cap: self.words.cap,
            w_len: &mut self.words.len,
            words: &mut self.words.ev,
            p_cap: self.pairs.cap,
            p_len: &mut self.pairs.len,
            pairs: &mut self.pairs.ev,
            weights,
            overflow: &mut self.overflow,
            spilled: &mut self.spilled,
        }
    }

    /// Adds the current slot's increments into `pool` (in the order they were sent, after
    /// the slot's overflow increments if it has any) and empties the slot. `weights` is the
    /// plain table's weight list.
    #[inline]
    pub(crate) fn consume_into(&mut self, pool: &mut [f64], weights: &[f64]) {
        if self.slots == 0 {
            return;
        }
        let s = self.cur;
        let width = self.width;
        let pool = &mut pool[..width];
        if self.spilled[s] {
            let o = &mut self.overflow[s * width..(s + 1) * width];
            for (p, o) in pool.iter_mut().zip(o.iter_mut()) {
                *p += std::mem::take(o);
            }
            self.spilled[s] = false;
        }
        let (cap, l) = (self.words.cap, self.words.len[s]);
        for &w in &self.words.ev[s * cap..s * cap + l] {
            pool[csr::target(w) as usize] += weights[csr::weight_index(w)];
        }
        self.words.len[s] = 0;
        let (cap, l) = (self.pairs.cap, self.pairs.len[s]);
        for &(t, w) in &self.pairs.ev[s * cap..s * cap + l] {
            pool[t as usize] += w;
        }
        self.pairs.len[s] = 0;
    }

    pub(crate) fn advance(&mut self) {
        if self.slots > 0 {
            self.cur += 1;
            if self.cur == self.slots {
                self.cur = 0;
            }
        }
    }

    pub(crate) fn clear(&mut self) {
        self.words.len.fill(0);
        self.pairs.len.fill(0);
        self.overflow.fill(0.0);
        self.spilled.fill(false);
        self.cur = 0;
    }

    /// Heap bytes held.
    pub(crate) fn heap_bytes(&self) -> usize {
        use std::mem::size_of_val as b;
        self.words.bytes()
            + self.pairs.bytes()
            + b(self.overflow.as_slice())
            + b(self.spilled.as_slice())
    }
}

/// See [`Rings::sender`].
pub(crate) struct Sender<'a> {
    cur: usize,
    slots: usize,
    width: usize,
    w_cap: usize,
    w_len: &'a mut [usize],
    words: &'a mut [u64],
    p_cap: usize,
    p_len: &'a mut [usize],
    pairs: &'a mut [(u32, f64)],
    weights: &'a [f64],
    overflow: &'a mut [f64],
    spilled: &'a mut [bool],
}

impl Sender<'_> {
    #[inline(always)]
    fn slot(&self, d: usize) -> usize {
        let slot = self.cur + d;
        if slot >= self.slots {
            slot - self.slots
        } else {
            slot
        }
    }

    #[cold]
    fn spill(&mut self, slot: usize, target: u32, w: f64) {
        self.overflow[slot * self.width + target as usize] += w;
        self.spilled[slot] = true;
    }

    /// Sends plain synapse word `word` (whose weight is in the table) to arrive `d ≥ 1`
    /// steps from now (one synapse of [`Sender::send_row`]).
    #[cfg(test)]
    pub(crate) fn push_word(&mut self, word: u64, d: usize) {
        let slot = self.slot(d);
        let l = self.w_len[slot];
        if l < self.w_cap {
            self.words[slot * self.w_cap + l] = word;
            self.w_len[slot] = l + 1;
        } else {
            let w = self.weights[csr::weight_index(word)];
            self.spill(slot, csr::target(word), w);
        }
    }

    /// Sends every synapse of `row` (plain table words whose weights are in the table):
    /// delay 0 straight into `pool`, the others as [`Sender::push_word`], in row order. Not
    /// inlined: in a function of its own, the loop keeps the lists and their lengths in
    /// registers.
    #[inline(never)]
    pub(crate) fn send_row(&mut self, row: &[u64], pool: &mut [f64]) {
        let (cur, slots, cap, weights) = (self.cur, self.slots, self.w_cap, self.weights);
        for &w in row {
            let d = csr::delay(w);
            if d == 0 {
                pool[csr::target(w) as usize] += weights[csr::weight_index(w)];
                continue;
            }
            let slot = if cur + d >= slots {
                cur + d - slots
            } else {
                cur + d
            };
            let l = self.w_len[slot];
            if l < cap {
                self.words[slot * cap + l] = w;
                self.w_len[slot] = l + 1;
            } else {
                self.spill(slot, csr::target(w), weights[csr::weight_index(w)]);
            }
        }
    }

    /// Adds `w` to pool `target` arriving `d ≥ 1` steps from now.
    #[inline(always)]
    pub(crate) fn push(&mut self, target: u32, d: usize, w: f64) {
        let slot = self.slot(d);
        let l = self.p_len[slot];
        if l < self.p_cap {
            self.pairs[slot * self.p_cap + l] = (target, w);
            self.p_len[slot] = l + 1;
        } else {
            self.spill(slot, target, w);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{csr, Rings};

    /// Consumes the current slot into zero pools and returns them.
    fn take(r: &mut Rings) -> Vec<f64> {
        let mut a = vec![0.0; r.width];
        r.consume_into(&mut a, &[0.5, 4.0]);
        a
    }

    #[test]
    fn an_increment_arrives_after_exactly_its_delay() {
        for (delayed, hint) in [(100, 0.0), (1, 0.0)] {
            for d in 1..=4 {
                let mut r = Rings::new(4, 3, 0, delayed, hint);
                // Step 0 consumes its slot, then pushes: the increment arrives in step d.
                take(&mut r);
                r.push(2, d, 1.5);
                r.advance();
                for step in 1..=8 {
                    let expect = if step == d { 1.5 } else { 0.0 };
                    assert_eq!(take(&mut r)[2], expect, "d {d} step {step}");
                    r.advance();
                }
            }
        }
    }

    #[test]
    fn overflow_keeps_every_increment() {
        // Capacity 2 events per slot (width 4 / 2), bound 100: the rest spill.
        let mut r = Rings::new(3, 4, 0, 100, 0.0);
        assert_eq!(r.pairs.cap, 2);
        take(&mut r);
        for k in 0..10 {
            r.push(k % 4, 2, 1.0 + k as f64);
        }
        r.push(1, 1, 0.25);
        r.advance();
        assert_eq!(take(&mut r), vec![0.0, 0.25, 0.0, 0.0]);
        r.advance();
        // Pool 0: 1 + 5 + 9, pool 1: 2 + 6 + 10, pool 2: 3 + 7, pool 3: 4 + 8.
        assert_eq!(take(&mut r), vec![15.0, 18.0, 10.0, 12.0]);
        r.advance();
        assert_eq!(take(&mut r), vec![0.0; 4]);
        r.advance();
        // The slot is reused cleanly after spilling.
        r.push(3, 3, 2.0);
        r.advance();
        r.advance();
        r.advance();
        assert_eq!(take(&mut r), vec![0.0, 0.0, 0.0, 2.0]);
    }

    #[test]
    fn table_words_take_their_weight_when_consumed() {
        // Word lists of 2 events per slot (width 4 / 2), the rest spill with their weight.
        let mut r = Rings::new(2, 4, 100, 0, 0.0);
        assert_eq!(r.word_capacity(), 2);
        take(&mut r);
        {
            let weights = [0.5, 4.0];
            let mut tx = r.sender(&weights);
            tx.push_word(csr::pack(1, 1, 0), 1);
            tx.push_word(csr::pack(1, 1, 1), 1);
            tx.push_word(csr::pack(3, 1, 1), 1);
            tx.push(2, 1, 0.25);
        }
        r.advance();
        assert_eq!(take(&mut r), vec![0.0, 4.5, 0.25, 4.0]);
        r.advance();
        assert_eq!(take(&mut r), vec![0.0; 4]);
    }
}
