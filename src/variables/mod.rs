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
//!
//! # Access by value reference
//!
//! `fmi2Get*` and `fmi2Set*` run every communication step for every input and output, so a
//! value reference is turned into its value with a few loads and a branch: the table holds,
//! per value reference, its base type, its [`Role`] and the byte offset of its scalar in the
//! struct, and [`VariableTable::read`], [`VariableTable::write`] and [`Values::read`] read or
//! write the scalar there (no call through the field's `slot`, no [`Value`] in between). This
//! is the one place outside `crate::fmi` with `unsafe` code, because a place computed once
//! and used by offset cannot be expressed with references. Its soundness rests on two
//! things, both checked here: a [`Place`] is made only by [`Place::of`], whose contract
//! (an `offset_of!` of a field of the given [`Storage`] type, which [`crate::model_variables!`]
//! fulfils) says that `S` holds that many scalars of that type there; and [`Storage`] is
//! sealed, so its types are exactly `f64`, `i32`, `bool` and arrays of them. An access reads a
//! scalar only when the value reference's storage type is the type asked for.

pub mod number;
pub mod units;

use std::collections::HashMap;
use std::marker::PhantomData;

pub use number::Num;
pub use units::{DisplayUnit, Quantity, Unit};

/// `causality` of a variable (FMI 2.0 section 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    /// Computed by the model and not an output: the state derivatives of Model Exchange.
    Local,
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
    /// The variable's name where it is not the field's (a name that is no Rust identifier).
    pub name: Option<&'static str>,
}

impl Meta {
    const fn new(causality: Causality, variability: Variability, kind: Kind) -> Meta {
        Meta {
            causality,
            variability,
            kind,
            name: None,
        }
    }
    /// A local Real variable of the given quantity: computed by the model, not an output (a
    /// continuous state of Model Exchange).
    pub const fn local(q: &'static Quantity) -> Meta {
        Meta::new(Causality::Local, Variability::Continuous, real(q))
    }
    /// The time derivative of a continuous state, named `name` (`der(<state>)`, FMI 2.0
    /// section 2.2.7): a local Real variable of the given quantity.
    pub const fn derivative(name: &'static str, q: &'static Quantity) -> Meta {
        let mut meta = Meta::new(Causality::Local, Variability::Continuous, real(q));
        meta.name = Some(name);
        meta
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
    pub const fn elements(self) -> usize {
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

mod sealed {
    /// Seals [`super::Storage`] and [`super::Scalar`]: the typed access by offset relies on
    /// their implementations being exactly the ones in this module.
    pub trait Sealed {}
}

/// Rust types that can hold a variable: scalars, vectors and matrices of f64, i32 and bool
/// (sealed: a [`Place`] relies on these being all of them).
pub trait Storage: sealed::Sealed {
    const SHAPE: Shape;
    /// The base type a variable of this storage is accessed with.
    const BASE: BaseType;
    fn slot(&self) -> Slot<'_>;
    fn slot_mut(&mut self) -> SlotMut<'_>;
}

macro_rules! impl_storage {
    ($t:ty, $variant:ident) => {
        impl sealed::Sealed for $t {}
        impl<const N: usize> sealed::Sealed for [$t; N] {}
        impl<const R: usize, const C: usize> sealed::Sealed for [[$t; C]; R] {}
        impl Scalar for $t {
            const BASE: BaseType = BaseType::$variant;
        }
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

/// The Rust type of a scalar of each base type: `f64`, `i32` (Integer and Enumeration) and
/// `bool` (sealed).
pub trait Scalar: sealed::Sealed + Copy {
    const BASE: BaseType;
}

/// Where a field's scalars lie in its struct `S`: the byte offset of the first, their type
/// and their number (row-major for a matrix). Made only by [`Place::of`] (see the module
/// documentation, "Access by value reference").
pub struct Place<S> {
    offset: usize,
    storage: BaseType,
    elements: usize,
    _struct: PhantomData<fn(S) -> S>,
}

impl<S> Clone for Place<S> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<S> Copy for Place<S> {}

impl<S> std::fmt::Debug for Place<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Place")
            .field("offset", &self.offset)
            .field("storage", &self.storage)
            .field("elements", &self.elements)
            .finish()
    }
}

impl<S> Place<S> {
    /// The place of a field of type `T` at byte `offset` of `S`.
    ///
    /// # Safety
    /// `offset` is `core::mem::offset_of!(S, field)` of a field `field` of `S` whose type is
    /// `T`, and `S` is not packed (the field is aligned): then `S` holds
    /// `T::SHAPE.elements()` aligned scalars of `T::BASE`'s Rust type, one after the other,
    /// from `offset` on ([`Storage`] is sealed, so `T` is one of its own types).
    pub const unsafe fn of<T: Storage>(offset: usize) -> Place<S> {
        Place {
            offset,
            storage: T::BASE,
            elements: T::SHAPE.elements(),
            _struct: PhantomData,
        }
    }
}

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
    /// Where the field's scalars lie in `S`, for the access by value reference.
    pub place: Place<S>,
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
                    name: match $meta.name {
                        Some(name) => name,
                        None => stringify!($field),
                    },
                    description: concat!($($doc),+),
                    meta: $meta,
                    shape: <$ty as $crate::variables::Storage>::SHAPE,
                    slot: |v: &$name| $crate::variables::Storage::slot(&v.$field),
                    slot_mut: |v: &mut $name| $crate::variables::Storage::slot_mut(&mut v.$field),
                    // SAFETY: the offset of field `$field` of `$name`, whose type is `$ty`;
                    // aligned, as `slot` above borrows the field, which a packed struct would
                    // not allow.
                    place: unsafe {
                        $crate::variables::Place::of::<$ty>(::core::mem::offset_of!($name, $field))
                    },
                }, )*
            ];
        }
    };
}

/// What a variable is to an importer, for the rules of who may set it when.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    Output,
    Input,
    FixedParameter,
    TunableParameter,
}

impl Role {
    pub const fn of(meta: Meta) -> Role {
        match (meta.causality, meta.variability) {
            // Read-only, written by the model like the outputs.
            (Causality::Output | Causality::Local, _) => Role::Output,
            (Causality::Input, _) => Role::Input,
            (Causality::Parameter, Variability::Tunable) => Role::TunableParameter,
            (Causality::Parameter, _) => Role::FixedParameter,
        }
    }
}

/// A set of [`Role`]s, one bit each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Roles(u8);

impl Roles {
    pub const NONE: Roles = Roles(0);

    pub const fn with(self, role: Role) -> Roles {
        Roles(self.0 | 1 << role as u8)
    }

    /// Whether one of the roles is in `other` too.
    pub const fn meets(self, other: Roles) -> bool {
        self.0 & other.0 != 0
    }
}

/// What the rules of `fmi2Get*` and `fmi2Set*` need to know of a value reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Access {
    pub base: BaseType,
    pub role: Role,
}

/// Where a value reference points: its field and element (for its name), and its scalar's
/// byte offset and type in the struct.
#[derive(Clone, Copy, Debug)]
struct Locator {
    offset: u32,
    field: u16,
    element: u16,
    /// The storage type, which is the variable's base type ([`VariableTable::new`] checks).
    base: BaseType,
    role: Role,
}

/// A value reference as the getters and setters of one base type see it, in four bytes: the
/// byte offset of its scalar in the struct and its role's bit ([`Roles`]), or 0 when it is
/// not a variable of that base type (no role bit, so no call admits it). One load and a bit
/// test check a value reference ([`VariableTable::check`]), another load of it and one of
/// the value read it ([`Values::read`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Site(u32);

impl Site {
    const NONE: Site = Site(0);
    /// Bits below the offset: the role bits.
    const SHIFT: u32 = 4;

    fn new(offset: u32, role: Role) -> Site {
        assert!(
            offset < 1 << (32 - Site::SHIFT),
            "a struct of less than 256 MiB"
        );
        Site(offset << Site::SHIFT | Roles::NONE.with(role).0 as u32)
    }

    fn roles(self) -> Roles {
        Roles((self.0 & ((1 << Site::SHIFT) - 1)) as u8)
    }

    fn offset(self) -> usize {
        (self.0 >> Site::SHIFT) as usize
    }
}

/// The [`Site`]s of every value reference, by value reference, for each storage type (Real,
/// Integer, Boolean): a variable of another base type is [`Site::NONE`] among them.
struct Sites([Vec<Site>; 3]);

impl Sites {
    /// The sites for base type `base` (none for String: no storage holds one).
    #[inline(always)]
    fn of(&self, base: BaseType) -> &[Site] {
        match base {
            BaseType::Real => &self.0[0],
            BaseType::Integer => &self.0[1],
            BaseType::Boolean => &self.0[2],
            BaseType::String => &[],
        }
    }
}

/// The site of value reference `vr` in `sites`, if it is a variable of their base type.
#[inline(always)]
fn site(sites: &[Site], vr: u32) -> Option<Site> {
    let site = *sites.get(usize::try_from(vr).ok()?)?;
    (site != Site::NONE).then_some(site)
}

impl Locator {
    fn access(&self) -> Access {
        Access {
            base: self.base,
            role: self.role,
        }
    }
}

/// The bytes of one scalar of a storage type.
const fn scalar_size(base: BaseType) -> usize {
    match base {
        BaseType::Real => size_of::<f64>(),
        BaseType::Integer => size_of::<i32>(),
        BaseType::Boolean => size_of::<bool>(),
        BaseType::String => panic!("no storage holds a String"),
    }
}

/// The scalar of value reference `vr` in the struct at `vars`, if it is a `T`.
///
/// # Safety
/// `vars` points to a live struct whose table's sites for `T::BASE` `sites` are (its
/// [`VariableTable::sites`]), and may be read for as long as the call.
#[inline(always)]
unsafe fn read_at<T: Scalar>(vars: *const u8, sites: &[Site], vr: u32) -> Option<T> {
    let site = site(sites, vr)?;
    // SAFETY: `site` is the site of a scalar of storage type `T::BASE`, whose Rust type is
    // `T` (both sealed), at byte `site.offset()` of the struct (computed from its field's
    // `Place` in `VariableTable::new`), so the read is in bounds, aligned and of an
    // initialized `T`; `vars` points to that struct by the contract above.
    Some(unsafe { vars.add(site.offset()).cast::<T>().read() })
}

/// Writes `x` into the scalar of value reference `vr` in the struct at `vars`, if it is a `T`.
///
/// # Safety
/// As for [`read_at`], and the struct may be written: nothing else refers to it during the
/// call.
#[inline(always)]
unsafe fn write_at<T: Scalar>(vars: *mut u8, sites: &[Site], vr: u32, x: T) -> Option<()> {
    let site = site(sites, vr)?;
    // SAFETY: as in `read_at`: a `T` inside the struct, which the caller lets us write.
    unsafe { vars.add(site.offset()).cast::<T>().write(x) };
    Some(())
}

/// One scalar FMI variable as it appears in the model description.
pub struct ScalarVariable<'a> {
    pub name: String,
    pub value_reference: u32,
    pub description: &'a str,
    pub meta: Meta,
    pub start: Value,
}

/// The value references of the variables of `causality` and base type `base` among
/// `variables`, in their order: what a master sets or gets at every step (for tests, tools and
/// benches).
pub fn value_references_of(
    variables: &[ScalarVariable],
    causality: Causality,
    base: BaseType,
) -> Vec<u32> {
    variables
        .iter()
        .filter(|v| v.meta.causality == causality && v.meta.kind.base_type() == base)
        .map(|v| v.value_reference)
        .collect()
}

/// The index over a model's fields: value reference to storage, and the scalar variables.
pub struct VariableTable<S: 'static> {
    fields: &'static [Field<S>],
    by_vr: Vec<Locator>,
    /// The same value references by base type, for the getters and setters.
    sites: Sites,
    /// The Real inputs and outputs, by the locator of each scalar: checked at every step.
    real_inputs: Vec<Locator>,
    real_outputs: Vec<Locator>,
}

/// The variables of one instance, to be read by value reference without their struct's type:
/// what the getters of the C boundary read from ([`VariableTable::values`]).
#[derive(Clone, Copy)]
pub struct Values<'a> {
    vars: *const u8,
    sites: &'a Sites,
    _vars: PhantomData<&'a ()>,
}

impl Values<'_> {
    /// The value of `vr`, if it exists and is a `T`.
    #[inline(always)]
    pub fn read<T: Scalar>(&self, vr: u32) -> Option<T> {
        // SAFETY: `vars` and `sites` come from one `VariableTable::values` call: a struct and
        // its table, the struct borrowed for as long as `self` lives.
        unsafe { read_at(self.vars, self.sites.of(T::BASE), vr) }
    }
}

impl<S: Default + 'static> VariableTable<S> {
    /// The table of `fields`. Panics when a field's [`Place`] does not agree with its
    /// declaration (type and number of scalars), which [`crate::model_variables!`] rules out.
    pub fn new(fields: &'static [Field<S>]) -> VariableTable<S> {
        let mut by_vr = Vec::new();
        for (f, field) in fields.iter().enumerate() {
            let place = field.place;
            assert!(
                place.storage == field.meta.kind.base_type()
                    && place.elements == field.shape.elements(),
                "{}: its place does not fit its declaration",
                field.name
            );
            let size = scalar_size(place.storage);
            assert!(place.offset + place.elements * size <= size_of::<S>());
            let role = Role::of(field.meta);
            for element in 0..place.elements {
                by_vr.push(Locator {
                    offset: u32::try_from(place.offset + element * size)
                        .expect("a struct of less than 4 GiB"),
                    field: u16::try_from(f).expect("fewer than 65536 fields"),
                    element: u16::try_from(element).expect("fewer than 65536 elements"),
                    base: place.storage,
                    role,
                });
            }
        }
        let sites_of = |base: BaseType| {
            by_vr
                .iter()
                .map(|loc| match loc.base == base {
                    true => Site::new(loc.offset, loc.role),
                    false => Site::NONE,
                })
                .collect()
        };
        let sites = Sites([
            sites_of(BaseType::Real),
            sites_of(BaseType::Integer),
            sites_of(BaseType::Boolean),
        ]);
        let reals = |c: Causality| {
            by_vr
                .iter()
                .filter(|loc| {
                    loc.base == BaseType::Real && fields[usize::from(loc.field)].meta.causality == c
                })
                .copied()
                .collect()
        };
        // (Not the state derivatives: they follow from the finite inputs and outputs, and a
        // derivative beyond floating point shows as a non-finite output at the next step.)
        let (real_inputs, real_outputs) = (reals(Causality::Input), reals(Causality::Output));
        VariableTable {
            fields,
            by_vr,
            sites,
            real_inputs,
            real_outputs,
        }
    }

    pub fn fields(&self) -> &'static [Field<S>] {
        self.fields
    }

    /// The first Real scalar of causality `causality` (Input or Output) in `vars` that is NaN
    /// or infinite: its field's name and its value. Checked at every step, so the common case
    /// (all finite) is one pass of loads and integer ands of `is_finite` (an exponent test),
    /// without a branch per value and without the chain of floating-point additions (four
    /// cycles each) that a sum of `x * 0` would make.
    pub fn non_finite(&self, vars: &S, causality: Causality) -> Option<(&'static str, f64)> {
        let reals: &[Locator] = match causality {
            Causality::Input => &self.real_inputs,
            Causality::Output => &self.real_outputs,
            _ => &[],
        };
        let base: *const u8 = std::ptr::from_ref(vars).cast();
        // SAFETY: each locator is one of `by_vr`'s with base type Real, so it points to an `f64`
        // inside `*vars`, in bounds and aligned (`VariableTable::new` built it from the field's
        // `Place`), and `vars` is borrowed for the call.
        let real = |loc: &Locator| unsafe { base.add(loc.offset as usize).cast::<f64>().read() };
        if reals
            .iter()
            .fold(true, |all, loc| all & real(loc).is_finite())
        {
            return None;
        }
        reals.iter().find_map(|loc| {
            let v = real(loc);
            (!v.is_finite()).then_some((self.fields[usize::from(loc.field)].name, v))
        })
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

    /// The base type and role of value reference `vr`, if there is one.
    pub fn access(&self, vr: u32) -> Option<Access> {
        let loc = self.by_vr.get(usize::try_from(vr).ok()?)?;
        Some(loc.access())
    }

    /// Checks that every value reference of `vr` is a variable of base type `base` with one
    /// of the roles `admitted`: the roles they have (to tell whether an output or a parameter
    /// is among them), or the first one refused ([`VariableTable::access`] tells why). A load
    /// and a bit test per value reference.
    #[inline(always)]
    pub fn check(&self, base: BaseType, vr: &[u32], admitted: Roles) -> Result<Roles, u32> {
        let sites = self.sites.of(base);
        let mut met = 0;
        for &r in vr {
            let roles = site(sites, r).map_or(Roles::NONE, Site::roles);
            if !roles.meets(admitted) {
                return Err(r);
            }
            met |= roles.0;
        }
        Ok(Roles(met))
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

    /// The value of `vr` in `vars`, if it exists and is a `T`.
    #[inline]
    pub fn read<T: Scalar>(&self, vars: &S, vr: u32) -> Option<T> {
        // SAFETY: `vars` is a live `S`, borrowed for the call, and this is `S`'s table.
        unsafe { read_at(std::ptr::from_ref(vars).cast(), self.sites.of(T::BASE), vr) }
    }

    /// Writes `x` into `vr` of `vars`, if it exists and is a `T`.
    #[inline]
    pub fn write<T: Scalar>(&self, vars: &mut S, vr: u32, x: T) -> Option<()> {
        // SAFETY: `vars` is a live `S`, borrowed mutably for the call, and this is `S`'s
        // table.
        unsafe {
            write_at(
                std::ptr::from_mut(vars).cast(),
                self.sites.of(T::BASE),
                vr,
                x,
            )
        }
    }

    /// `vars` to be read by value reference without naming `S` ([`Values::read`]).
    pub fn values<'a>(&'a self, vars: &'a S) -> Values<'a> {
        Values {
            vars: std::ptr::from_ref(vars).cast(),
            sites: &self.sites,
            _vars: PhantomData,
        }
    }

    /// Reads the scalar value of `vr` from `vars`.
    pub fn get(&self, vars: &S, vr: u32) -> Option<Value> {
        match self.access(vr)?.base {
            BaseType::Real => self.read::<f64>(vars, vr).map(Value::Real),
            BaseType::Integer => self.read::<i32>(vars, vr).map(Value::Integer),
            BaseType::Boolean => self.read::<bool>(vars, vr).map(Value::Boolean),
            BaseType::String => None,
        }
    }

    /// Writes `value` into `vr`; `None` (nothing written) when there is no such variable or
    /// the base types differ.
    pub fn set(&self, vars: &mut S, vr: u32, value: Value) -> Option<()> {
        match value {
            Value::Real(x) => self.write(vars, vr, x),
            Value::Integer(x) => self.write(vars, vr, x),
            Value::Boolean(x) => self.write(vars, vr, x),
        }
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
