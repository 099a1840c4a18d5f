//! Delay rings: conductance increments waiting for their arrival step.
//!
//! `slots` slots (the largest delay in steps), each a compact list of `(pool, increment)`
//! events in the order they were sent. An increment with delay `d ≥ 1` sent during step `s`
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
//! Capacity: a slot can never hold more events than there are delayed synapses (each one
//! sends at most once per arrival step). When that bound is small, each list is given it and
//! can never fill. Otherwise a list holds `max(pools / 2, bound · 50 Hz · dt)` events (enough
//! for every neuron firing at 50 Hz on average) and the events beyond that go into a dense
//! overflow ring of `slots × pools` increments, allocated with the kernel, so that no step
//! ever allocates. A slot that overflowed adds its dense part first, then its list; which
//! events overflow depends only on the spec and the spike history, so the summation order,
//! and the result, are still reproducible bit for bit.

#[derive(Clone, Debug)]
pub(crate) struct Rings {
    /// Number of slots (the largest delay in steps; 0 when every delay is 0).
    pub(crate) slots: usize,
    /// Number of pools.
    pub(crate) width: usize,
    /// The slot consumed by the current step.
    pub(crate) cur: usize,
    /// Events each slot's list can hold.
    pub(crate) cap: usize,
    /// Events in each slot's list.
    len: Vec<usize>,
    /// `slots × cap`: pool and increment of each event.
    target: Vec<u32>,
    weight: Vec<f64>,
    /// `slots × width` overflow increments (empty when a list can never fill).
    overflow: Vec<f64>,
    /// Whether each slot has increments in `overflow`.
    spilled: Vec<bool>,
}

impl Rings {
    /// `delayed` is the number of synapses with a delay ≥ 1, `events_hint` the list capacity
    /// wanted when that bound is large (see the module docs).
    pub(crate) fn new(max_delay: usize, width: usize, delayed: usize, events_hint: usize) -> Rings {
        let bound = delayed;
        let cap = if max_delay == 0 {
            0
        } else {
            bound.min((width / 2).max(events_hint).max(1))
        };
        let overflow = if cap < bound {
            vec![0.0; max_delay * width]
        } else {
            Vec::new()
        };
        Rings {
            slots: max_delay,
            width,
            cur: 0,
            cap,
            len: vec![0; max_delay],
            target: vec![0; max_delay * cap],
            weight: vec![0.0; max_delay * cap],
            overflow,
            spilled: vec![false; max_delay],
        }
    }

    /// Rings whose lists hold `cap` events (to exercise the overflow path).
    #[cfg(test)]
    pub(crate) fn with_capacity(max_delay: usize, width: usize, cap: usize) -> Rings {
        let mut r = Rings::new(max_delay, width, usize::MAX, 0);
        r.cap = cap;
        r.target = vec![0; max_delay * cap];
        r.weight = vec![0.0; max_delay * cap];
        r
    }

    /// Adds `w` to pool `target` arriving `d ≥ 1` steps from now.
    #[cfg(test)]
    pub(crate) fn push(&mut self, target: u32, d: usize, w: f64) {
        self.sender().push(target, d, w);
    }

    /// A view for sending many events: the buffers as local slices, so that a loop over
    /// synapses keeps them in registers.
    #[inline(always)]
    pub(crate) fn sender(&mut self) -> Sender<'_> {
        Sender {
            cur: self.cur,
            slots: self.slots,
            cap: self.cap,
            width: self.width,
            len: &mut self.len,
            target: &mut self.target,
            weight: &mut self.weight,
            overflow: &mut self.overflow,
            spilled: &mut self.spilled,
        }
    }

    /// Adds the current slot's increments into `pool` (in the order they were sent, after
    /// the slot's overflow increments if it has any) and empties the slot.
    #[inline]
    pub(crate) fn consume_into(&mut self, pool: &mut [f64]) {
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
        let l = self.len[s];
        let base = s * self.cap;
        let (t, w) = (&self.target[base..base + l], &self.weight[base..base + l]);
        for (&t, &w) in t.iter().zip(w) {
            pool[t as usize] += w;
        }
        self.len[s] = 0;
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
        self.len.fill(0);
        self.overflow.fill(0.0);
        self.spilled.fill(false);
        self.cur = 0;
    }

    /// Heap bytes held.
    pub(crate) fn heap_bytes(&self) -> usize {
        use std::mem::size_of_val as b;
        b(self.len.as_slice())
            + b(self.target.as_slice())
            + b(self.weight.as_slice())
            + b(self.overflow.as_slice())
            + b(self.spilled.as_slice())
    }
}

/// See [`Rings::sender`].
pub(crate) struct Sender<'a> {
    cur: usize,
    slots: usize,
    cap: usize,
    width: usize,
    len: &'a mut [usize],
    target: &'a mut [u32],
    weight: &'a mut [f64],
    overflow: &'a mut [f64],
    spilled: &'a mut [bool],
}

impl Sender<'_> {
    /// Adds `w` to pool `target` arriving `d ≥ 1` steps from now.
    #[inline(always)]
    pub(crate) fn push(&mut self, target: u32, d: usize, w: f64) {
        let mut slot = self.cur + d;
        if slot >= self.slots {
            slot -= self.slots;
        }
        let l = self.len[slot];
        if l < self.cap {
            let e = slot * self.cap + l;
            self.target[e] = target;
            self.weight[e] = w;
            self.len[slot] = l + 1;
        } else {
            self.overflow[slot * self.width + target as usize] += w;
            self.spilled[slot] = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Rings;

    /// Consumes the current slot into zero pools and returns them.
    fn take(r: &mut Rings) -> Vec<f64> {
        let mut a = vec![0.0; r.width];
        r.consume_into(&mut a);
        a
    }

    #[test]
    fn an_increment_arrives_after_exactly_its_delay() {
        for (delayed, hint) in [(100, 0), (1, 0)] {
            for d in 1..=4 {
                let mut r = Rings::new(4, 3, delayed, hint);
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
        let mut r = Rings::new(3, 4, 100, 0);
        assert_eq!(r.cap, 2);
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
}
