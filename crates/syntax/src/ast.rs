//! The owned syntax tree of one `.snn` file.
//!
//! Invariants:
//! - Every node has a [`Span`] into the file it was parsed from (imported ASTs use
//!   `Span::default()`; their provenance travels separately).
//! - Names are not resolved: a [`NeuronDecl::base`] may name a model (`lif`, `graded`) or a
//!   `params` set; lowering decides. The one piece of scoping the parser does is telling
//!   loop variables from literal index elements ([`IndexKind`]), because it is lexical.
//! - Quantities keep the text as written (for printing) *and* the value in SI units with its
//!   dimension (for lowering): [`QuantityLit`].
//! - Comments are trivia: leading comment lines and one end-of-line comment per item are
//!   kept in [`Trivia`], and those inside a parameter or argument list in [`ParamTrivia`],
//!   so that the formatter keeps them. The only comments it cannot keep are those inside an
//!   empty list or inside a value (`tune(1 uS, /* here */ …)`); `spinal fmt` refuses to
//!   drop them.
//!
//! Which items may appear where (the parser enforces it): at the top level every
//! [`ItemKind`]; inside a `module` or `for` body only [`ItemKind::Neuron`],
//! [`ItemKind::Instance`], [`ItemKind::Connection`], [`ItemKind::For`],
//! [`ItemKind::Sense`] and [`ItemKind::Motor`].

use crate::source::{FileId, Span};
use crate::units::{Dim, NamedDim, Quantity, UnitError};
use serde::Serialize;

/// One parsed file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ast {
    /// The file it came from.
    pub file: FileId,
    /// Items in source order.
    pub items: Vec<Item>,
    /// Comments after the last item.
    pub end_comments: Vec<String>,
    /// The whole file.
    pub span: Span,
}

/// Comments and blank lines around an item, kept so the formatter preserves them.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct Trivia {
    /// Lines before the item, in order: each is a comment as written (`// …` or
    /// `/* … */`), or the empty string for one blank line (runs of blank lines collapse).
    pub leading: Vec<String>,
    /// A comment on the same line after the item (`// …`).
    pub trailing: Option<String>,
}

/// A name as written.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Ident {
    /// The text.
    pub name: String,
    /// Where it is.
    pub span: Span,
}

impl Ident {
    /// An identifier at `span`.
    #[must_use]
    pub fn new(name: impl Into<String>, span: Span) -> Self {
        Self {
            name: name.into(),
            span,
        }
    }
}

/// One item (declaration or statement) with its comments.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Item {
    /// What it is.
    pub kind: ItemKind,
    /// The whole item (without its comments).
    pub span: Span,
    /// Comments attached to it.
    pub trivia: Trivia,
}

impl Item {
    /// An item without comments.
    #[must_use]
    pub fn new(kind: ItemKind, span: Span) -> Self {
        Self {
            kind,
            span,
            trivia: Trivia::default(),
        }
    }
}

/// The kinds of item.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum ItemKind {
    /// `network NAME`: the network's name (defaults to the file stem when absent).
    Network(Ident),
    /// `body NAME` or `body NAME { sensor …; muscle … }`.
    Body(BodyDecl),
    /// `sim { dt = 0.1 ms  duration = 30 s  seed = 1 }`.
    Sim(SimDecl),
    /// `include "path.snn"`.
    Include(Include),
    /// `index Side = { L, R }`.
    Index(IndexSet),
    /// `params NAME : BASE { … }`.
    Params(ParamsDecl),
    /// `synapse NAME : BASE { … }`.
    Synapse(SynapseDecl),
    /// `module NAME(p: type = default, …) { … }`.
    Module(ModuleDecl),
    /// `instance NAME[idx] = MODULE(arg = value, …)`.
    Instance(InstanceDecl),
    /// `neuron NAME[idx] : BASE { … }`.
    Neuron(NeuronDecl),
    /// `PATH ARROW PATH : SYNAPSE { … }`.
    Connection(Connection),
    /// `for VAR in SET { … }`.
    For(ForLoop),
    /// `sense SENSOR -> NEURON : transfer(…)`.
    Sense(SenseBinding),
    /// `motor NEURON -> MUSCLE`.
    Motor(MotorBinding),
}

/// `body …`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyDecl {
    /// The body's name (`biped`, or the name of a declared interface).
    pub name: Ident,
    /// `Some` for a declared interface `body NAME { … }`; `None` for a known body.
    pub interface: Option<Vec<BodyMember>>,
    /// The whole declaration.
    pub span: Span,
}

/// One member of a declared body interface.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyMember {
    /// Sensor or muscle.
    pub kind: BodyMemberKind,
    /// Its name.
    pub name: Ident,
    /// `sensor heel_contact[Side] : force` declares one per element of `Side`.
    pub over: Option<Ident>,
    /// The whole member.
    pub span: Span,
}

/// Sensor (with what it measures) or muscle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum BodyMemberKind {
    /// `sensor NAME : KIND`.
    Sensor(SensorKind),
    /// `muscle NAME`.
    Muscle,
}

/// What a declared sensor measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum SensorKind {
    /// A contact or load force (N).
    Force,
    /// A joint angle (rad).
    Angle,
    /// A joint angular velocity (rad/s).
    Velocity,
    /// A muscle length (m).
    Length,
    /// A muscle tension (N).
    Tension,
}

impl SensorKind {
    /// Every kind.
    pub const ALL: [SensorKind; 5] = [
        SensorKind::Force,
        SensorKind::Angle,
        SensorKind::Velocity,
        SensorKind::Length,
        SensorKind::Tension,
    ];

    /// The keyword (`force`).
    #[must_use]
    pub fn keyword(self) -> &'static str {
        match self {
            SensorKind::Force => "force",
            SensorKind::Angle => "angle",
            SensorKind::Velocity => "velocity",
            SensorKind::Length => "length",
            SensorKind::Tension => "tension",
        }
    }

    /// The inverse of [`SensorKind::keyword`].
    #[must_use]
    pub fn from_keyword(word: &str) -> Option<SensorKind> {
        SensorKind::ALL
            .iter()
            .copied()
            .find(|k| k.keyword() == word)
    }

    /// The dimension of the sensor's reading.
    #[must_use]
    pub fn dim(self) -> Dim {
        match self {
            SensorKind::Force | SensorKind::Tension => Dim::FORCE,
            SensorKind::Angle => Dim::ANGLE,
            SensorKind::Velocity => Dim::ANGULAR_VELOCITY,
            SensorKind::Length => Dim::LENGTH,
        }
    }
}

/// `sim { … }`: settings as written; lowering knows their names (`dt`, `duration`, `seed`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimDecl {
    /// The settings in source order.
    pub settings: Vec<Param>,
    /// The whole block.
    pub span: Span,
}

/// `include "path"`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Include {
    /// The path as written (unquoted, escapes resolved), relative to the including file.
    pub path: String,
    /// The string literal.
    pub path_span: Span,
}

/// `index NAME = { A, B, … }`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct IndexSet {
    /// The set's name.
    pub name: Ident,
    /// Its elements in order.
    pub elements: Vec<Ident>,
}

/// `params NAME : BASE { … }`: a named parameter set. `BASE` is a model (`lif`, `graded`)
/// or another `params` set it inherits from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParamsDecl {
    /// The set's name.
    pub name: Ident,
    /// A model name or a parent set.
    pub base: Ident,
    /// The parameters it sets.
    pub params: Vec<Param>,
}

/// The neuron models known to the language (what a `params`/`neuron` base may name).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ModelKind {
    /// Leaky integrate-and-fire, spiking.
    Lif,
    /// Non-spiking (graded) membrane.
    Graded,
}

impl ModelKind {
    /// The keyword (`lif`).
    #[must_use]
    pub fn keyword(self) -> &'static str {
        match self {
            ModelKind::Lif => "lif",
            ModelKind::Graded => "graded",
        }
    }

    /// The model a base name denotes, if it is a model name rather than a `params` set.
    #[must_use]
    pub fn from_name(name: &str) -> Option<ModelKind> {
        match name {
            "lif" => Some(ModelKind::Lif),
            "graded" => Some(ModelKind::Graded),
            _ => None,
        }
    }
}

/// `synapse NAME : BASE { … }`. `BASE` is a synapse kind (`spiking`, `graded`,
/// `electrical`) or another synapse type it inherits from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SynapseDecl {
    /// The type's name.
    pub name: Ident,
    /// A synapse kind or a parent type.
    pub base: Ident,
    /// Its parameters (`stp = depress(…)` among them).
    pub params: Vec<Param>,
}

/// The synapse kinds known to the language.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum SynapseKind {
    /// Conductance raised by presynaptic spikes.
    Spiking,
    /// Non-spiking chemical synapse driven by the presynaptic potential.
    Graded,
    /// Gap junction.
    Electrical,
}

impl SynapseKind {
    /// The keyword (`spiking`).
    #[must_use]
    pub fn keyword(self) -> &'static str {
        match self {
            SynapseKind::Spiking => "spiking",
            SynapseKind::Graded => "graded",
            SynapseKind::Electrical => "electrical",
        }
    }

    /// The kind a base name denotes, if it is a kind rather than a parent type.
    #[must_use]
    pub fn from_name(name: &str) -> Option<SynapseKind> {
        match name {
            "spiking" => Some(SynapseKind::Spiking),
            "graded" => Some(SynapseKind::Graded),
            "electrical" => Some(SynapseKind::Electrical),
            _ => None,
        }
    }
}

/// `module NAME(params) { body }`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModuleDecl {
    /// The module's name.
    pub name: Ident,
    /// Its typed parameters.
    pub params: Vec<ModuleParam>,
    /// Its contents.
    pub body: Block,
}

/// `name: type = default` in a module signature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModuleParam {
    /// The parameter's name.
    pub name: Ident,
    /// Its type.
    pub ty: ParamType,
    /// Where the type is written.
    pub ty_span: Span,
    /// The default value, if any.
    pub default: Option<Value>,
    /// The whole parameter.
    pub span: Span,
}

/// The type of a module parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ParamType {
    /// A quantity of this dimension (`current`, `conductance`, …; `number` is
    /// [`NamedDim::Dimensionless`]).
    Quantity(NamedDim),
    /// `bool`.
    Bool,
}

impl ParamType {
    /// The keyword (`current`, `bool`).
    #[must_use]
    pub fn keyword(self) -> &'static str {
        match self {
            ParamType::Quantity(d) => d.keyword(),
            ParamType::Bool => "bool",
        }
    }

    /// The inverse of [`ParamType::keyword`].
    #[must_use]
    pub fn from_keyword(word: &str) -> Option<ParamType> {
        if word == "bool" {
            Some(ParamType::Bool)
        } else {
            NamedDim::from_keyword(word).map(ParamType::Quantity)
        }
    }
}

/// A `{ … }` body of a module or loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Block {
    /// Items in source order.
    pub items: Vec<Item>,
    /// Comments after the last item, before `}`.
    pub end_comments: Vec<String>,
    /// From `{` to `}`.
    pub span: Span,
}

/// `instance NAME[idx] = MODULE(args)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InstanceDecl {
    /// The instance's name.
    pub name: Ident,
    /// `hip[s]`: one instance per loop iteration, named with the index.
    pub index: Option<IndexExpr>,
    /// The module instantiated.
    pub module: Ident,
    /// Named arguments.
    pub args: Vec<Param>,
}

/// `neuron NAME[idx] : BASE { overrides }`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NeuronDecl {
    /// The neuron's name.
    pub name: Ident,
    /// `heel_sn[s]`.
    pub index: Option<IndexExpr>,
    /// A model (`lif`, `graded`) or a `params` set.
    pub base: Ident,
    /// Parameters set on this neuron (empty when there is no `{ … }`).
    pub params: Vec<Param>,
}

/// `from ARROW to : synapse { overrides }`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Connection {
    /// Presynaptic neuron.
    pub from: Path,
    /// The arrow.
    pub arrow: Arrow,
    /// Postsynaptic neuron.
    pub to: Path,
    /// The synapse type.
    pub synapse: Ident,
    /// Parameters overridden on this connection.
    pub params: Vec<Param>,
}

/// An arrow and where it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Arrow {
    /// Which arrow.
    pub kind: ArrowKind,
    /// The arrow's text.
    pub span: Span,
}

/// The three arrows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ArrowKind {
    /// `->`: excitatory chemical synapse.
    Excite,
    /// `-|`: inhibitory chemical synapse.
    Inhibit,
    /// `<->`: electrical synapse (gap junction), symmetric.
    Electrical,
}

impl ArrowKind {
    /// The arrow as written.
    #[must_use]
    pub fn symbol(self) -> &'static str {
        match self {
            ArrowKind::Excite => "->",
            ArrowKind::Inhibit => "-|",
            ArrowKind::Electrical => "<->",
        }
    }
}

/// `for VAR in SET { body }`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForLoop {
    /// The loop variable.
    pub var: Ident,
    /// The index set iterated over.
    pub set: Ident,
    /// The body, instantiated once per element.
    pub body: Block,
}

/// A dotted path to a neuron, sensor or muscle: `hip[other(s)].ext`, `rg.a`, `heel_sn[s]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Path {
    /// At least one segment.
    pub segments: Vec<Segment>,
    /// The whole path.
    pub span: Span,
}

/// `name` or `name[index]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Segment {
    /// The name.
    pub name: Ident,
    /// The index, if any.
    pub index: Option<IndexExpr>,
    /// The segment.
    pub span: Span,
}

/// What is inside `[…]`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct IndexExpr {
    /// Which form.
    pub kind: IndexKind,
    /// From `[` to `]` exclusive of the brackets.
    pub span: Span,
}

/// The forms of an index.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub enum IndexKind {
    /// A loop variable in scope: `hip[s]`.
    Var(Ident),
    /// An element named directly: `hip[L]` (any name that is not a loop variable in scope).
    Literal(Ident),
    /// `other(s)`: the other element of a two-element set; the argument is a loop variable.
    Other(Ident),
}

/// `sense SENSOR -> NEURON : transfer(args)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SenseBinding {
    /// The body sensor, e.g. `heel_contact[s]`.
    pub sensor: Path,
    /// The neuron receiving the current.
    pub neuron: Path,
    /// How the reading becomes a current.
    pub transfer: Transfer,
}

/// `motor NEURON -> MUSCLE [: transfer(args)]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotorBinding {
    /// The motoneuron.
    pub neuron: Path,
    /// The muscle it activates.
    pub muscle: Path,
    /// How its potential becomes an activation; `None` = the body's default mapping.
    pub transfer: Option<Transfer>,
}

/// `linear(gain = …)`, `sigmoid(max = …, mid = …, slope = …)`, `window(lo = …, hi = …, gain = …)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Transfer {
    /// Which function.
    pub kind: TransferKind,
    /// Where its name is.
    pub kind_span: Span,
    /// Named arguments.
    pub args: Vec<Param>,
    /// The whole call.
    pub span: Span,
}

/// Transfer functions from a sensor reading (or potential) to a current (or activation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum TransferKind {
    /// `gain · x` (optionally `+ offset`).
    Linear,
    /// `max / (1 + exp(-slope (x - mid)))`.
    Sigmoid,
    /// `gain` while `lo ≤ x ≤ hi`, else 0.
    Window,
    /// `gain` during the first `width` of every `period` from `lo`, while `lo ≤ x ≤ hi`.
    Pulses,
}

impl TransferKind {
    /// Every kind.
    pub const ALL: [TransferKind; 4] = [
        TransferKind::Linear,
        TransferKind::Sigmoid,
        TransferKind::Window,
        TransferKind::Pulses,
    ];

    /// The keyword (`linear`).
    #[must_use]
    pub fn keyword(self) -> &'static str {
        match self {
            TransferKind::Linear => "linear",
            TransferKind::Sigmoid => "sigmoid",
            TransferKind::Window => "window",
            TransferKind::Pulses => "pulses",
        }
    }

    /// The inverse of [`TransferKind::keyword`].
    #[must_use]
    pub fn from_keyword(word: &str) -> Option<TransferKind> {
        TransferKind::ALL
            .iter()
            .copied()
            .find(|k| k.keyword() == word)
    }
}

/// `name = value`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Param {
    /// The parameter's name.
    pub name: Ident,
    /// Its value.
    pub value: Value,
    /// The whole assignment.
    pub span: Span,
    /// Comments around it inside its list.
    #[serde(skip_serializing_if = "ParamTrivia::is_empty")]
    pub trivia: ParamTrivia,
}

/// Comments around one parameter of a `{ … }` or `( … )` list.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct ParamTrivia {
    /// Lines before it (as [`Trivia::leading`]).
    pub leading: Vec<String>,
    /// A comment on the same line after it.
    pub trailing: Option<String>,
    /// Lines after it, before the list closes (only on the last parameter).
    pub after: Vec<String>,
}

impl ParamTrivia {
    /// No comments at all.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.leading.is_empty() && self.trailing.is_none() && self.after.is_empty()
    }
}

/// A parameter value with its span.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Value {
    /// Which form.
    pub kind: ValueKind,
    /// The value's text.
    pub span: Span,
}

/// The forms of a value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum ValueKind {
    /// A number with a unit: `-60 mV`.
    Quantity(QuantityLit),
    /// A bare number: `0.95`, `1`.
    Number(NumberLit),
    /// `true` / `false`.
    Bool(bool),
    /// A name: a module parameter in scope.
    Ref(Ident),
    /// `tune(init, lo .. hi)`: a value the tuner may change within bounds.
    Tune(Box<Tune>),
    /// `depress(factor, tau)` / `facilitate(factor, tau)` / `facilitate_add(factor, tau)`:
    /// short-term plasticity.
    Stp(Box<Stp>),
}

/// A bare number as written.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NumberLit {
    /// Its value.
    pub value: f64,
    /// Its text, e.g. `0.10` (printed back unchanged).
    pub text: String,
}

impl NumberLit {
    /// A number whose text is the shortest that reads back exactly.
    #[must_use]
    pub fn new(value: f64) -> Self {
        Self {
            value,
            text: format!("{value}"),
        }
    }
}

/// A number with a unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QuantityLit {
    /// The number as written (in the written unit).
    pub number: NumberLit,
    /// The unit as written, e.g. `nA/N`.
    pub unit: String,
    /// Where the unit is.
    pub unit_span: Span,
    /// The value in SI units and its dimension.
    pub si: Quantity,
}

impl QuantityLit {
    /// A quantity of `number` in unit `unit` (text as the printer will write it).
    ///
    /// # Errors
    /// When `unit` is not a unit the language knows.
    pub fn new(number: f64, unit: &str) -> Result<Self, UnitError> {
        let u = crate::units::parse_unit(unit)?;
        Ok(Self {
            number: NumberLit::new(number),
            unit: unit.to_string(),
            unit_span: Span::default(),
            si: Quantity::new(number, u),
        })
    }

    /// A quantity given in SI, written in `unit` (e.g. `from_si(1e-8, "nF")` is `10 nF`).
    ///
    /// # Errors
    /// When `unit` is not a unit the language knows.
    pub fn from_si(value_si: f64, unit: &str) -> Result<Self, UnitError> {
        let u = crate::units::parse_unit(unit)?;
        let number = value_si / u.factor;
        // Round away the noise of the division (1e-8 / 1e-9 = 10.000000000000002).
        let rounded: f64 = format!("{number:.12e}").parse().unwrap_or(number);
        Ok(Self {
            number: NumberLit::new(rounded),
            unit: unit.to_string(),
            unit_span: Span::default(),
            si: Quantity {
                value_si,
                dim: u.dim,
            },
        })
    }
}

/// `tune(init, lo .. hi)`. The three are plain values (quantities or numbers).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tune {
    /// The starting value.
    pub init: Value,
    /// The lower bound.
    pub lo: Value,
    /// The upper bound.
    pub hi: Value,
}

/// `depress(factor, tau)` / `facilitate(factor, tau)` / `facilitate_add(factor, tau)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stp {
    /// Depression or facilitation.
    pub kind: StpKind,
    /// Relative change of transmission per spike (a number; may be `tune(…)`).
    pub factor: Value,
    /// Recovery time constant (a time; may be `tune(…)`).
    pub tau: Value,
}

/// Direction of short-term plasticity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum StpKind {
    /// Each spike multiplies transmission by a factor below 1.
    Depress,
    /// Each spike multiplies transmission by a factor above 1.
    Facilitate,
    /// Each spike adds `factor − 1` (factor ≥ 1) to the relative transmission: AnimatLab's
    /// facilitation, `Gf ← Gf + G (RelFacil − 1)`.
    FacilitateAdd,
}

impl StpKind {
    /// The keyword (`depress`).
    #[must_use]
    pub fn keyword(self) -> &'static str {
        match self {
            StpKind::Depress => "depress",
            StpKind::Facilitate => "facilitate",
            StpKind::FacilitateAdd => "facilitate_add",
        }
    }
}

impl Value {
    /// A value at `span`.
    #[must_use]
    pub fn new(kind: ValueKind, span: Span) -> Self {
        Self { kind, span }
    }

    /// The quantity in SI, for a quantity or a bare number (dimensionless); for `tune` its
    /// initial value. `None` for booleans, references and plasticity.
    #[must_use]
    pub fn as_quantity(&self) -> Option<Quantity> {
        match &self.kind {
            ValueKind::Quantity(q) => Some(q.si),
            ValueKind::Number(n) => Some(Quantity::dimensionless(n.value)),
            ValueKind::Tune(t) => t.init.as_quantity(),
            ValueKind::Bool(_) | ValueKind::Ref(_) | ValueKind::Stp(_) => None,
        }
    }
}

impl Ast {
    /// The items of this file, recursively including those inside modules and loops,
    /// in source order (a pre-order walk).
    pub fn walk_items(&self) -> impl Iterator<Item = &Item> {
        let mut stack: Vec<&Item> = self.items.iter().rev().collect();
        std::iter::from_fn(move || {
            let item = stack.pop()?;
            match &item.kind {
                ItemKind::Module(m) => stack.extend(m.body.items.iter().rev()),
                ItemKind::For(f) => stack.extend(f.body.items.iter().rev()),
                _ => {}
            }
            Some(item)
        })
    }

    /// The network name declared with `network NAME`, if any.
    #[must_use]
    pub fn network_name(&self) -> Option<&Ident> {
        self.items.iter().find_map(|i| match &i.kind {
            ItemKind::Network(n) => Some(n),
            _ => None,
        })
    }
}
