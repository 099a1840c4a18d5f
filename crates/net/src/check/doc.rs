//! Documentation of the codes lowering reports (the check rules document themselves in
//! their own files).
//!
//! # E0101 unknown name
//! **What it checks.** Every name resolves: neurons, instances, modules, params sets,
//! synapse types, index sets, loop variables, module parameters.
//! **Why it matters.** A misspelt name would otherwise silently drop a connection.
//! **Example.** `rg.a -> hip[L].exten : exc` — **Instead.** `hip[L].ext` (the message
//! suggests the closest declared name).
//!
//! # E0102 duplicate name
//! **What it checks.** No two declarations of one kind share a name; no neuron or
//! instance name is made twice by an expansion. **Why.** The second would silently replace
//! the first. **Example.** `neuron a : lif` twice. **Instead.** Rename one.
//!
//! # E0103 kind mismatch
//! **What it checks.** `<->` uses an electrical type and `->`/`-|` a chemical one; a
//! connection names neurons, not instances. **Example.** `a <-> b : inh`. **Instead.**
//! `a -| b : inh`, or an electrical type.
//!
//! # E0104 unknown parameter
//! **What it checks.** Each `name = value` names a parameter the model, synapse kind or
//! `sim` block has (`V_th` on a graded neuron is one it does not have). **Example.**
//! `neuron a : lif { Vth = -50 mV }` — **Instead.** `V_th`.
//!
//! # E0105 arguments
//! **What it checks.** A module instance gives only parameters the module declares and
//! every parameter without a default; a transfer function gets its parameters.
//! **Example.** `instance rg = hco(driv = 15 nA)` — **Instead.** `drive = 15 nA`.
//!
//! # E0106 `other(s)` over a set that is not a pair
//! **What it checks.** `other(s)` is used only over a set of exactly two elements.
//! **Why.** "The other one" of three legs is not defined. **Example.** `index Leg = { A,
//! B, C }` then `x[other(l)]`. **Instead.** Name the element.
//!
//! # E0107 unknown index element
//! **What it checks.** A literal index (`hip[L]`) is an element of some index set.
//! **Example.** `hip[Left]` with `index Side = { L, R }`. **Instead.** `hip[L]`.
//!
//! # E0108 inheritance cycle
//! **What it checks.** A params set or synapse type chain ends in a model or kind.
//! **Example.** `params a : b { }  params b : a { }`. **Instead.** `params a : lif`.
//!
//! # E0109 parameter set twice
//! **What it checks.** One parameter list sets each parameter once. **Example.**
//! `{ C = 10 nF  C = 20 nF }`. **Instead.** Keep one.
//!
//! # E0201 wrong dimension, E0202 missing unit, E0203 unexpected unit, E0204 wrong kind
//! **What it checks.** Each value has the dimension its parameter needs: a voltage for
//! `E_rest`, a conductance for `g_max`, a bare number for an STP factor, `true`/`false`
//! for `reset`. **Why.** `g_max = -80 mV` is a typo that units catch; a bare `10` could
//! be nF or pF. **Example.** `C = 10`, `E_syn = 1 uS`, `stp = depress(0.9 ms, 1 s)`.
//! **Instead.** `C = 10 nF`, `E_syn = -80 mV`, `depress(0.9, 1 s)`.
//!
//! # E0305, E0307, E0308, E0309 values known to be wrong while lowering
//! `sim` settings out of range (`dt = 0 ms`, a seed that is not a whole number) are E0307;
//! `tune(init, lo .. hi)` with `lo >= hi` or `init` outside is E0308; a depression factor
//! outside (0, 1] or a facilitation factor below 1 is E0309.
//!
//! # E0405 unknown body
//! **What it checks.** `body NAME` names the biped or declares an interface. **Example.**
//! `body rat`. **Instead.** `body rat { sensor hip_angle : angle  muscle biceps }`.
//!
//! # E0501 module recursion, E0502 expansion too large, E0503 nesting too deep
//! **What it checks.** Before anything is expanded, the program's size is counted: a
//! module that instantiates itself (directly or through others), more than
//! 1 000 000 neurons or 50 000 000 synapses, or instances nested more than 32 deep are
//! refused. **Why.** Otherwise a two-line program could exhaust memory or never finish.
//! **Instead.** Fewer instances; no self-instantiation.
