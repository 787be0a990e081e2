//! Link arguments of the cdylib: it exports the 44 FMI 2.0 functions and nothing else.
//!
//! rustc exports every `#[no_mangle]` function of every crate linked into a cdylib, so fmi-sys's
//! internal `callback_log` would become a 45th export. How it is hidden depends on the linker:
//! - GNU ld (the host build): `--exclude-libs,ALL` hides the symbols of every archive, rlibs
//!   included, whatever rustc's version script lists;
//! - zig (the linux64 build through cargo-zigbuild, `scripts/build`): zig rejects
//!   `--exclude-libs`, and its lld merges a second version script, `src/fmi/exports.map`, that
//!   keeps only `fmi2*` global;
//! - the win64 build: a PE linker exports whatever rustc's `.def` file lists, which a build
//!   script cannot change; `scripts/win64-linker` narrows that file.
//!
//! `tests/signatures.rs` checks the host library's exports, `tests/python/test_platforms.py`
//! those of the packed binaries.

fn main() {
    println!("cargo:rerun-if-changed=src/fmi/exports.map");
    let zig = std::env::var("RUSTC_LINKER").is_ok_and(|linker| linker.contains("zigcc"));
    match std::env::var("CARGO_CFG_TARGET_OS").as_deref() {
        Ok("linux") if zig => {
            let map = concat!(env!("CARGO_MANIFEST_DIR"), "/src/fmi/exports.map");
            println!("cargo:rustc-cdylib-link-arg=-Wl,--version-script={map}");
        }
        Ok("linux") => println!("cargo:rustc-cdylib-link-arg=-Wl,--exclude-libs,ALL"),
        _ => {}
    }
}
