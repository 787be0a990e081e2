//! The variable table: one declaration per model variable, the single source of truth for
//! value references, start values, units, causality and documentation.
//!
//! A model declares its variables once with [`crate::model_variables!`]. The macro generates a plain
//! data struct (one field per variable; vectors and matrices are arrays) whose `Default` holds
//! the start values, and a table of [`Field`]s describing each field. From that table come the
//! value references (sequential, in declaration order, one per scalar element), `fmi2Get*` /
//! `fmi2Set*` (see [`VariableTable`]) and the generated `modelDescription.xml`
//! ([`crate::model_description`]). Doc comments on the fields become the variable descriptions.
//!
//! FMI 2.0 has no array variables, so a `[f64; 10]` field becomes ten scalar variables named with
//! the structured naming convention, `name[1]` .. `name[10]`, and a `[[f64; 10]; 10]` field
//! becomes `name[i,j]` in row-major order (FMI 2.0 section 2.2.9).

pub mod number;
pub mod units;

use std::collections::HashMap;

pub use number::Num;
pub use units::{DisplayUnit, Quantity, Unit};

/// `causality` of a variable (FMI 2.0 section 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// `variability` of a variable (FMI 2.0 section 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Parameter settable only before `fmi2ExitInitializationMode`.
    Fixed,
    /// Parameter also settable between communication steps.
    Tunable,
    /// Integer, Boolean and Enumeration inputs and outputs.
    Discrete,
    /// Real inputs and outputs.
    Continuous,
}

/// An FMI enumeration type (`<SimpleType><Enumeration>`); item values start at 1.
#[derive(Debug)]
pub struct EnumType {
    pub name: &'static str,
    pub description: &'static str,
    /// `(item name, item description)`, item `i` (0-based) has value `i + 1`.
    pub items: &'static [(&'static str, &'static str)],
}

impl EnumType {
    /// The item name of `value`, if it is one of the items.
    pub fn item_name(&self, value: i32) -> Option<&'static str> {
        let index = usize::try_from(value).ok()?.checked_sub(1)?;
        self.items.get(index).map(|(name, _)| *name)
    }
}

/// The FMI base type of a variable and its type-specific attributes.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    Real {
        quantity: Option<&'static Quantity>,
        min: Option<f64>,
        max: Option<f64>,
    },
    Integer {
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean,
    Enumeration(&'static EnumType),
}

/// The FMI base type a value reference is accessed with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
}

impl BaseType {
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
        }
    }
}

impl Kind {
    pub const fn base_type(&self) -> BaseType {
        match self {
            Kind::Real { .. } => BaseType::Real,
            Kind::Integer { .. } | Kind::Enumeration(_) => BaseType::Integer,
            Kind::Boolean => BaseType::Boolean,
        }
    }
}

/// Everything about a variable except its name, description, storage and start value.
#[derive(Clone, Copy, Debug)]
pub struct Meta {
    pub causality: Causality,
    pub variability: Variability,
    pub kind: Kind,
}

impl Meta {
    const fn new(causality: Causality, variability: Variability, kind: Kind) -> Meta {
        Meta {
            causality,
            variability,
            kind,
        }
    }
    /// A continuous Real input of the given quantity.
    pub const fn input(q: &'static Quantity) -> Meta {
        Meta::new(Causality::Input, Variability::Continuous, real(q))
    }
    /// A continuous Real output of the given quantity.
    pub const fn output(q: &'static Quantity) -> Meta {
        Meta::new(Causality::Output, Variability::Continuous, real(q))
    }
    /// A discrete Integer output.
    pub const fn integer_output() -> Meta {
        let kind = Kind::Integer {
            min: None,
            max: None,
        };
        Meta::new(Causality::Output, Variability::Discrete, kind)
    }
    /// A discrete Boolean output.
    pub const fn boolean_output() -> Meta {
        Meta::new(Causality::Output, Variability::Discrete, Kind::Boolean)
    }
    /// A fixed Real parameter of the given quantity.
    pub const fn parameter(q: &'static Quantity) -> Meta {
        Meta::new(Causality::Parameter, Variability::Fixed, real(q))
    }
    /// A fixed Integer parameter with bounds.
    pub const fn integer_parameter(min: i32, max: i32) -> Meta {
        let kind = Kind::Integer {
            min: Some(min),
            max: Some(max),
        };
        Meta::new(Causality::Parameter, Variability::Fixed, kind)
    }
    /// A fixed Boolean parameter.
    pub const fn boolean_parameter() -> Meta {
        Meta::new(Causality::Parameter, Variability::Fixed, Kind::Boolean)
    }
    /// A fixed Enumeration parameter.
    pub const fn enum_parameter(e: &'static EnumType) -> Meta {
        Meta::new(
            Causality::Parameter,
            Variability::Fixed,
            Kind::Enumeration(e),
        )
    }
    /// The same parameter, but tunable between steps.
    pub const fn tunable(mut self) -> Meta {
        self.variability = Variability::Tunable;
        self
    }
    /// Lower bound (Real variables), written as `min` in the model description.
    pub const fn min(mut self, bound: f64) -> Meta {
        if let Kind::Real { quantity, max, .. } = self.kind {
            self.kind = Kind::Real {
                quantity,
                min: Some(bound),
                max,
            };
        }
        self
    }
    /// Upper bound (Real variables), written as `max` in the model description.
    pub const fn max(mut self, bound: f64) -> Meta {
        if let Kind::Real { quantity, min, .. } = self.kind {
            self.kind = Kind::Real {
                quantity,
                min,
                max: Some(bound),
            };
        }
        self
    }
}

const fn real(q: &'static Quantity) -> Kind {
    Kind::Real {
        quantity: Some(q),
        min: None,
        max: None,
    }
}

/// Borrowed storage of one field, as the flat list of its scalar elements.
pub enum Slot<'a> {
    Real(&'a [f64]),
    Integer(&'a [i32]),
    Boolean(&'a [bool]),
}

/// Mutable storage of one field.
pub enum SlotMut<'a> {
    Real(&'a mut [f64]),
    Integer(&'a mut [i32]),
    Boolean(&'a mut [bool]),
}

/// How a field's scalar elements are named.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Scalar,
    Vector(usize),
    Matrix(usize, usize),
}

impl Shape {
    /// Number of scalar elements.
    pub fn elements(self) -> usize {
        match self {
            Shape::Scalar => 1,
            Shape::Vector(n) => n,
            Shape::Matrix(r, c) => r * c,
        }
    }

    /// The FMI structured name of element `index` (row-major for matrices, 1-based).
    pub fn element_name(self, base: &str, index: usize) -> String {
        match self {
            Shape::Scalar => base.to_owned(),
            Shape::Vector(_) => format!("{base}[{}]", index + 1),
            Shape::Matrix(_, cols) => format!("{base}[{},{}]", index / cols + 1, index % cols + 1),
        }
    }
}

/// Rust types that can hold a variable: scalars, vectors and matrices of f64, i32 and bool.
pub trait Storage {
    const SHAPE: Shape;
    /// The base type a variable of this storage is accessed with.
    const BASE: BaseType;
    fn slot(&self) -> Slot<'_>;
    fn slot_mut(&mut self) -> SlotMut<'_>;
}

macro_rules! impl_storage {
    ($t:ty, $variant:ident) => {
        impl Storage for $t {
            const SHAPE: Shape = Shape::Scalar;
            const BASE: BaseType = BaseType::$variant;
            fn slot(&self) -> Slot<'_> {
                Slot::$variant(std::slice::from_ref(self))
            }
            fn slot_mut(&mut self) -> SlotMut<'_> {
                SlotMut::$variant(std::slice::from_mut(self))
            }
        }
        impl<const N: usize> Storage for [$t; N] {
            const SHAPE: Shape = Shape::Vector(N);
            const BASE: BaseType = BaseType::$variant;
            fn slot(&self) -> Slot<'_> {
                Slot::$variant(self)
            }
            fn slot_mut(&mut self) -> SlotMut<'_> {
                SlotMut::$variant(self)
            }
        }
        impl<const R: usize, const C: usize> Storage for [[$t; C]; R] {
            const SHAPE: Shape = Shape::Matrix(R, C);
            const BASE: BaseType = BaseType::$variant;
            fn slot(&self) -> Slot<'_> {
                Slot::$variant(self.as_flattened())
            }
            fn slot_mut(&mut self) -> SlotMut<'_> {
                SlotMut::$variant(self.as_flattened_mut())
            }
        }
    };
}
impl_storage!(f64, Real);
impl_storage!(i32, Integer);
impl_storage!(bool, Boolean);

/// Whether a variable declared with `meta` can be stored as `base` (an Enumeration as an
/// Integer). [`crate::model_variables!`] checks every field with it at compile time.
pub const fn fits(base: BaseType, meta: Meta) -> bool {
    meta.kind.base_type() as u8 == base as u8
}

/// One declared field of a model's variable struct `S`.
pub struct Field<S> {
    pub name: &'static str,
    pub description: &'static str,
    pub meta: Meta,
    pub shape: Shape,
    pub slot: fn(&S) -> Slot<'_>,
    pub slot_mut: fn(&mut S) -> SlotMut<'_>,
}

/// A value read from or written to a scalar variable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// Declares a model's variables: the struct, its start values and its field table.
///
/// ```
/// use clutch_fmu::model_variables;
/// use clutch_fmu::variables::{Meta, units};
/// model_variables! {
///     /// Variables of the example.
///     pub struct ExampleVariables {
///         /// external torque
///         tau: f64 = 0.0, Meta::input(&units::TORQUE);
///     }
/// }
/// assert_eq!(ExampleVariables::FIELDS[0].name, "tau");
/// ```
///
/// A `Meta` that does not fit the field's type does not compile:
///
/// ```compile_fail,E0080
/// use clutch_fmu::model_variables;
/// use clutch_fmu::variables::{Meta, units};
/// model_variables! {
///     /// Variables of the example.
///     pub struct ExampleVariables {
///         /// external torque, stored as a flag
///         tau: bool = false, Meta::input(&units::TORQUE);
///     }
/// }
/// ```
#[macro_export]
macro_rules! model_variables {
    (
        $(#[$attr:meta])*
        pub struct $name:ident {
            $( $(#[doc = $doc:literal])+ $field:ident : $ty:ty = $start:expr, $meta:expr; )*
        }
    ) => {
        $(#[$attr])*
        #[derive(Clone, Debug, PartialEq, ::serde::Serialize, ::serde::Deserialize)]
        #[allow(non_snake_case)]
        pub struct $name {
            $( $(#[doc = $doc])+ pub $field: $ty, )*
        }

        impl Default for $name {
            /// The start values of every variable.
            fn default() -> Self {
                Self { $( $field: $start, )* }
            }
        }

        // A `Meta` whose kind does not fit the field's Rust type is a compile error here,
        // not a failed `fmi2Instantiate` at run time.
        const _: () = {
            $( assert!(
                $crate::variables::fits(<$ty as $crate::variables::Storage>::BASE, $meta),
                concat!(
                    "model_variables!: the Meta of `", stringify!($field),
                    "` does not fit its type `", stringify!($ty), "`"
                )
            ); )*
        };

        impl $name {
            /// The declaration of every field, in value-reference order.
            pub const FIELDS: &'static [$crate::variables::Field<$name>] = &[
                $( $crate::variables::Field {
                    name: stringify!($field),
                    description: concat!($($doc),+),
                    meta: $meta,
                    shape: <$ty as $crate::variables::Storage>::SHAPE,
                    slot: |v: &$name| $crate::variables::Storage::slot(&v.$field),
                    slot_mut: |v: &mut $name| $crate::variables::Storage::slot_mut(&mut v.$field),
                }, )*
            ];
        }
    };
}

/// Where a value reference points: field index and element index.
#[derive(Clone, Copy, Debug)]
struct Locator {
    field: u16,
    element: u16,
}

/// One scalar FMI variable as it appears in the model description.
pub struct ScalarVariable<'a> {
    pub name: String,
    pub value_reference: u32,
    pub description: &'a str,
    pub meta: Meta,
    pub start: Value,
}

/// The index over a model's fields: value reference to storage, and the scalar variables.
pub struct VariableTable<S: 'static> {
    fields: &'static [Field<S>],
    by_vr: Vec<Locator>,
    /// The input and the output fields, by index: checked at every step.
    inputs: Vec<usize>,
    outputs: Vec<usize>,
}

impl<S: Default + 'static> VariableTable<S> {
    pub fn new(fields: &'static [Field<S>]) -> VariableTable<S> {
        let mut by_vr = Vec::new();
        for (f, field) in fields.iter().enumerate() {
            for element in 0..field.shape.elements() {
                by_vr.push(Locator {
                    field: u16::try_from(f).expect("fewer than 65536 fields"),
                    element: u16::try_from(element).expect("fewer than 65536 elements"),
                });
            }
        }
        let with = |c: Causality| {
            (0..fields.len())
                .filter(|&f| fields[f].meta.causality == c)
                .collect()
        };
        VariableTable {
            fields,
            by_vr,
            inputs: with(Causality::Input),
            outputs: with(Causality::Output),
        }
    }

    pub fn fields(&self) -> &'static [Field<S>] {
        self.fields
    }

    /// The fields of causality `causality` (Input or Output), without scanning the others.
    pub fn fields_of(&self, causality: Causality) -> impl Iterator<Item = &'static Field<S>> {
        let list: &[usize] = match causality {
            Causality::Input => &self.inputs,
            Causality::Output => &self.outputs,
            _ => &[],
        };
        let fields = self.fields;
        list.iter().map(move |&f| &fields[f])
    }

    /// Number of scalar variables (and of value references).
    pub fn len(&self) -> usize {
        self.by_vr.len()
    }

    pub fn is_empty(&self) -> bool {
        self.by_vr.is_empty()
    }

    /// The field declaring value reference `vr`, if there is one.
    pub fn field(&self, vr: u32) -> Option<&'static Field<S>> {
        let loc = self.by_vr.get(usize::try_from(vr).ok()?)?;
        Some(&self.fields[usize::from(loc.field)])
    }

    /// The scalar name of value reference `vr`.
    pub fn name(&self, vr: u32) -> Option<String> {
        let loc = self.by_vr.get(usize::try_from(vr).ok()?)?;
        let field = &self.fields[usize::from(loc.field)];
        Some(
            field
                .shape
                .element_name(field.name, usize::from(loc.element)),
        )
    }

    /// Reads the scalar value of `vr` from `vars`.
    pub fn get(&self, vars: &S, vr: u32) -> Option<Value> {
        let loc = self.by_vr.get(usize::try_from(vr).ok()?)?;
        let field = &self.fields[usize::from(loc.field)];
        let e = usize::from(loc.element);
        Some(match (field.slot)(vars) {
            Slot::Real(v) => Value::Real(v[e]),
            Slot::Integer(v) => Value::Integer(v[e]),
            Slot::Boolean(v) => Value::Boolean(v[e]),
        })
    }

    /// Writes `value` into `vr`; the caller has checked that the base types agree.
    pub fn set(&self, vars: &mut S, vr: u32, value: Value) -> Option<()> {
        let loc = self.by_vr.get(usize::try_from(vr).ok()?)?;
        let field = &self.fields[usize::from(loc.field)];
        let e = usize::from(loc.element);
        match ((field.slot_mut)(vars), value) {
            (SlotMut::Real(v), Value::Real(x)) => v[e] = x,
            (SlotMut::Integer(v), Value::Integer(x)) => v[e] = x,
            (SlotMut::Boolean(v), Value::Boolean(x)) => v[e] = x,
            _ => return None,
        }
        Some(())
    }

    /// Every scalar variable with its start value, in value-reference order.
    pub fn scalar_variables(&self) -> Vec<ScalarVariable<'static>> {
        let start = S::default();
        (0..self.by_vr.len())
            .map(|i| {
                let vr = u32::try_from(i).expect("fewer than 2^32 variables");
                let field = self.field(vr).expect("vr in range");
                ScalarVariable {
                    name: self.name(vr).expect("vr in range"),
                    value_reference: vr,
                    description: field.description.trim(),
                    meta: field.meta,
                    start: self.get(&start, vr).expect("vr in range"),
                }
            })
            .collect()
    }

    /// Value references by scalar name (for tests and tools).
    pub fn value_references(&self) -> HashMap<String, u32> {
        (0..self.by_vr.len())
            .map(|i| {
                let vr = u32::try_from(i).expect("fewer than 2^32 variables");
                (self.name(vr).expect("vr in range"), vr)
            })
            .collect()
    }
}
