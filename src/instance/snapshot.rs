//! FMU state (FMI 2.0 section 2.1.8): a copy of everything that decides the simulation from
//! the instant it was taken, and its serialized form.
//!
//! In memory (`fmi2GetFMUstate`, `fmi2SetFMUstate`) a [`Snapshot`] holds the life-cycle state,
//! every variable value (parameters, inputs and the outputs as last computed), the experiment,
//! the last communication point and a copy of the whole model (its validated parameters too):
//! a Rust object this library made itself, so taking and restoring a state is a copy (fast:
//! nothing is rebuilt or checked; issue 15 measures it) and a restored instance continues bit
//! for bit as the original did. Not in it: the instance name,
//! the callbacks and the logging settings, which belong to the importer.
//!
//! The serialized form holds the same but, of the model, only its dynamic state
//! ([`crate::models::running`]: time, continuous and discrete state, held inputs, the start of
//! the linkage's trajectory, the integrator's memory). `fmi2DeSerializeFMUstate` rebuilds
//! everything that follows from the variables through the checks of initialization
//! ([`Model::configure`]) and installs the dynamic state only after checking it against that
//! configuration, so that a state forged with a valid checksum is rejected with a message
//! instead of reaching the model. A state in the Error life-cycle state keeps no model: none
//! of the functions allowed there uses it (fmi2Reset discards it).
//!
//! The serialized form is position independent and checked as a whole before any of it is
//! used (`docs/design/fmi.md`):
//!
//! ```text
//! magic "CLUTCHST" | format version u32 | GUID length u16 | GUID | payload length u64 |
//! payload | CRC-32 of all the bytes before it, u32
//! ```
//!
//! All integers little endian. The GUID ties a state to one model and one interface version:
//! a state of the other FMU, or of a build with another interface, is rejected by name. The
//! payload is the postcard encoding of, in this order: the life-cycle state, the variables,
//! the experiment, the model's dynamic state (an optional byte string, itself the postcard
//! encoding of the model's state) and the last communication point. postcard (serde) writes
//! fields in declaration order with floats as their IEEE bytes, so a round trip is exact.

use serde::{Deserialize, Serialize};

use super::lifecycle::State;
use super::{Experiment, Model};

/// The first bytes of every serialized state.
pub const MAGIC: [u8; 8] = *b"CLUTCHST";
/// Version of the layout above and of the payload's fields; a change to either increments it.
/// Version 2: the model's dynamic state instead of the whole model. Version 3: the experiment
/// names the interface the instance was made for.
pub const FORMAT_VERSION: u32 = 3;

/// Everything an FMU state restores.
#[derive(Clone)]
pub struct Snapshot<M: Model> {
    pub state: State,
    pub vars: M::Vars,
    pub experiment: Experiment,
    pub model: Option<M>,
    pub last_successful_time: f64,
}

/// The payload of the serialized form: a [`Snapshot`] with the model's dynamic state encoded.
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
struct Payload<M: Model> {
    state: State,
    vars: M::Vars,
    experiment: Experiment,
    model: Option<Vec<u8>>,
    last_successful_time: f64,
}

/// The serialized form of `snapshot` for the model with `guid`.
pub fn serialize<M: Model>(snapshot: &Snapshot<M>, guid: &str) -> Result<Vec<u8>, String> {
    let model = match (snapshot.state, &snapshot.model) {
        (State::Error, _) | (_, None) => None,
        (_, Some(m)) => Some(m.running().save()?),
    };
    let payload = Payload::<M> {
        state: snapshot.state,
        vars: snapshot.vars.clone(),
        experiment: snapshot.experiment,
        model,
        last_successful_time: snapshot.last_successful_time,
    };
    let payload = postcard::to_allocvec(&payload)
        .map_err(|e| format!("the FMU state could not be encoded: {e}"))?;
    let guid_len = u16::try_from(guid.len()).map_err(|_| "GUID too long".to_owned())?;
    let payload_len = u64::try_from(payload.len()).map_err(|_| "state too large".to_owned())?;
    let mut out = Vec::with_capacity(payload.len() + guid.len() + 26);
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&guid_len.to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&payload_len.to_le_bytes());
    out.extend_from_slice(&payload);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

/// Reads fields off the front of a byte string, naming what is missing.
struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        if self.bytes.len() < n {
            return Err(format!(
                "truncated: it ends in the {what} ({} of {n} bytes left)",
                self.bytes.len()
            ));
        }
        let (head, rest) = self.bytes.split_at(n);
        self.bytes = rest;
        Ok(head)
    }

    fn array<const K: usize>(&mut self, what: &str) -> Result<[u8; K], String> {
        let mut a = [0; K];
        a.copy_from_slice(self.take(K, what)?);
        Ok(a)
    }
}

/// The snapshot in `bytes`, after checking the magic, the format version, the model's GUID,
/// the length and the checksum, then the content: the experiment as `fmi2SetupExperiment`
/// checks it, a model exactly when the life-cycle state has one, its parameters as
/// initialization checks them, its dynamic state against them. Every failure names what is
/// wrong.
pub fn deserialize<M: Model>(bytes: &[u8], guid: &str) -> Result<Snapshot<M>, String> {
    let mut r = Reader { bytes };
    if r.array::<8>("magic number")? != MAGIC {
        return Err("it is not an FMU state of this library (wrong magic number)".to_owned());
    }
    let version = u32::from_le_bytes(r.array("format version")?);
    if version != FORMAT_VERSION {
        return Err(format!(
            "it has format version {version}; this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let guid_len = usize::from(u16::from_le_bytes(r.array("GUID length")?));
    let theirs = r.take(guid_len, "GUID")?;
    if theirs != guid.as_bytes() {
        return Err(format!(
            "it belongs to the model with GUID {}, not to this one ({guid})",
            String::from_utf8_lossy(theirs)
        ));
    }
    let payload_len = u64::from_le_bytes(r.array("payload length")?);
    let payload_len = usize::try_from(payload_len)
        .ok()
        .filter(|n| *n <= r.bytes.len())
        .ok_or_else(|| {
            format!(
                "truncated: its payload should have {payload_len} bytes but {} are left",
                r.bytes.len()
            )
        })?;
    let payload = r.take(payload_len, "payload")?;
    let crc = u32::from_le_bytes(r.array("checksum")?);
    if !r.bytes.is_empty() {
        return Err(format!("it has {} bytes after its checksum", r.bytes.len()));
    }
    let checked = &bytes[..bytes.len() - 4];
    if crc32fast::hash(checked) != crc {
        return Err("it is corrupt (checksum mismatch)".to_owned());
    }
    let (p, rest) = postcard::take_from_bytes::<Payload<M>>(payload)
        .map_err(|e| format!("its payload does not decode: {e}"))?;
    if !rest.is_empty() {
        return Err(format!("its payload has {} bytes left over", rest.len()));
    }
    p.experiment
        .check()
        .map_err(|m| format!("its experiment is invalid: {m}"))?;
    // The checksum guards against damage, not against a state forged with a valid checksum:
    // the content must be one this FMU can be in.
    let consistent = matches!(
        (p.state, &p.model),
        (
            State::Instantiated | State::InitializationMode | State::Error,
            None
        ) | (
            State::StepComplete | State::Terminated | State::EventMode | State::ContinuousTimeMode,
            Some(_)
        )
    );
    if !consistent || !p.experiment.interface.has(p.state) || !p.last_successful_time.is_finite() {
        return Err(format!(
            "its life-cycle state {} does not match its content (a state this FMU cannot be in, \
             for {:?})",
            p.state, p.experiment.interface
        ));
    }
    let model = match &p.model {
        None => None,
        Some(dynamic) => Some(restore::<M>(&p, dynamic)?),
    };
    Ok(Snapshot {
        state: p.state,
        vars: p.vars,
        experiment: p.experiment,
        model,
        last_successful_time: p.last_successful_time,
    })
}

/// The model of `p`: configured from its variables as initialization does, with the dynamic
/// state `dynamic` installed, at the state's last communication point.
fn restore<M: Model>(p: &Payload<M>, dynamic: &[u8]) -> Result<M, String> {
    let mut model = M::configure(&p.vars, &p.experiment)
        .map_err(|m| format!("its parameters are invalid: {m}"))?;
    model
        .running_mut()
        .install(dynamic)
        .map_err(|m| format!("its dynamic state cannot be installed: {m}"))?;
    let t = model.time();
    if t != p.last_successful_time {
        return Err(format!(
            "its model's time t ({}) must be its last communication point ({})",
            crate::variables::Num(t),
            crate::variables::Num(p.last_successful_time)
        ));
    }
    Ok(model)
}
