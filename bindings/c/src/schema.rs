//! Schemas: the interface a program is checked against.

use std::ffi::{c_char, CString};

use lingo::lang::schema::Schema;

use crate::guard::{self, c_str, guard, handle, out_ptr, put, Failure};
use crate::lingo_status;

/// A schema: a robot's inputs and output (controllers) or its reward
/// functions (reward programs). Immutable; may be shared by threads.
pub struct lingo_schema {
    pub(crate) schema: Schema,
    name: CString,
}

impl lingo_schema {
    fn new(schema: Schema) -> Self {
        // Schema names are identifiers; a NUL cannot be in one.
        let name = CString::new(schema.name.replace('\0', "")).unwrap_or_default();
        lingo_schema { schema, name }
    }
}

/// A schema bundled with lingo by name, e.g. `"panda-pick-and-place"` or
/// `"manipulator-reward"` (`lingo schema --list` names them all).
#[no_mangle]
pub unsafe extern "C" fn lingo_schema_bundled(
    name: *const c_char,
    out: *mut *mut lingo_schema,
    error: *mut c_char,
    error_size: usize,
) -> lingo_status {
    guard(error, error_size, || {
        out_ptr(out, "out")?;
        let name = c_str(name, "name")?;
        let schema = lingo::envs::schema(name).ok_or_else(|| {
            let known: Vec<&str> = lingo::envs::schema_names().collect();
            Failure::new(
                lingo_status::LINGO_ERROR_SCHEMA,
                format!(
                    "no bundled schema is named `{name}`; known: {}",
                    known.join(", ")
                ),
            )
        })?;
        put(out, lingo_schema::new(schema));
        Ok(())
    })
}

/// A schema from the text of a schema TOML file (`lingo schema NAME
/// --format toml` prints one to start from).
#[no_mangle]
pub unsafe extern "C" fn lingo_schema_from_toml(
    toml: *const c_char,
    out: *mut *mut lingo_schema,
    error: *mut c_char,
    error_size: usize,
) -> lingo_status {
    guard(error, error_size, || {
        out_ptr(out, "out")?;
        let text = c_str(toml, "toml")?;
        let schema = Schema::from_toml(text)
            .map_err(|e| Failure::new(lingo_status::LINGO_ERROR_SCHEMA, e.to_string()))?;
        put(out, lingo_schema::new(schema));
        Ok(())
    })
}

/// The schema's name (owned by the schema); NULL for a NULL schema.
#[no_mangle]
pub unsafe extern "C" fn lingo_schema_name(schema: *const lingo_schema) -> *const c_char {
    schema
        .as_ref()
        .map_or(std::ptr::null(), |s| s.name.as_ptr())
}

/// Whether the schema describes controllers (else reward programs).
#[no_mangle]
pub unsafe extern "C" fn lingo_schema_is_controller(schema: *const lingo_schema) -> bool {
    guard::value(false, || {
        handle(schema, "schema").is_ok_and(|s| s.schema.is_controller())
    })
}

/// Free a schema (NULL is a no-op). Programs compiled against it keep
/// their own copy.
#[no_mangle]
pub unsafe extern "C" fn lingo_schema_free(schema: *mut lingo_schema) {
    guard::free(schema);
}
