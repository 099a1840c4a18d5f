//! Delay rings: conductance increments waiting for their arrival step.
//!
//! Layout: `slots` slots, each a dense copy of the pool vector (class-major, `class · n +
//! neuron`). An increment with delay `d ≥ 1` sent during step `s` goes into slot
//! `(cur + d) mod slots`; step `s + d` adds that slot into the pools (after their decay) and
//! zeroes it. Delay 0 goes straight into the pools (the step's slot is already consumed when
//! spikes are delivered). `slots` = the largest delay, so each slot is reused exactly when it
//! has been emptied.

#[derive(Clone, Debug)]
pub(crate) struct Rings {
    /// Number of slots (the largest delay in steps; 0 when every delay is 0).
    pub(crate) slots: usize,
    /// Length of one slot (= number of pools).
    pub(crate) width: usize,
    /// The slot consumed by the current step.
    pub(crate) cur: usize,
    pub(crate) buf: Vec<f64>,
}

impl Rings {
    pub(crate) fn new(max_delay: usize, width: usize) -> Rings {
        Rings {
            slots: max_delay,
            width,
            cur: 0,
            buf: vec![0.0; max_delay * width],
        }
    }

    /// Adds `w` to pool `target` arriving `d ≥ 1` steps from now.
    #[inline(always)]
    pub(crate) fn push(&mut self, target: u32, d: usize, w: f64) {
        let mut slot = self.cur + d;
        if slot >= self.slots {
            slot -= self.slots;
        }
        self.buf[slot * self.width + target as usize] += w;
    }

    /// The slot the current step consumes.
    #[inline(always)]
    pub(crate) fn current_mut(&mut self) -> &mut [f64] {
        let w = self.width;
        &mut self.buf[self.cur * w..(self.cur + 1) * w]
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
        self.buf.fill(0.0);
        self.cur = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::Rings;

    #[test]
    fn an_increment_arrives_after_exactly_its_delay() {
        for d in 1..=4 {
            let mut r = Rings::new(4, 3);
            // Step 0 consumes its slot, then pushes: the increment arrives in step d.
            r.current_mut().fill(0.0);
            r.push(2, d, 1.5);
            r.advance();
            for step in 1..=8 {
                let expect = if step == d { 1.5 } else { 0.0 };
                assert_eq!(r.current_mut()[2], expect, "d {d} step {step}");
                r.current_mut().fill(0.0);
                r.advance();
            }
        }
    }
}
