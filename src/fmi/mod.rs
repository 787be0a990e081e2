//! The FMI 2.0 C boundary: the exported functions ([`api`]), the conversions and panic guard
//! they run through (`ffi`), and the importer's logger callback ([`logger`]).

pub mod api;
mod ffi;
pub mod logger;
