//! The model description of a model type, computed once per process and cached: the variable
//! table, its GUID, and lookup tables value reference -> variable per FMI type.

use crate::access::{self, Access};
use crate::model::Model;
use modeldesc::{ModelDescription, ScalarVariable, VarType};
use std::any::TypeId;
use std::collections::HashMap;
use std::ffi::{CStr, CString};
use std::sync::{Mutex, OnceLock};

/// A model type's description, GUID and value-reference index.
#[derive(Debug)]
pub struct Described {
    /// The description as [`Model::description`] returns it.
    pub md: ModelDescription,
    /// `modeldesc::guid_of(&md)`, what `fmi2Instantiate` expects as `fmuGUID`.
    pub guid: String,
    /// Per type (Real, Integer, Boolean, String): vr -> index into `md.variables`.
    index: [Vec<Option<usize>>; 4],
    /// Per type, parallel to `index`: the checks of the set and get path.
    access: [Vec<Access>; 4],
    /// A table error (duplicate value reference), reported at `fmi2Instantiate`.
    pub table_error: Option<String>,
    /// `modelDescription.xml` with the GUID filled, built on first request.
    xml: OnceLock<CString>,
}

/// Position of a type in the per-type arrays.
#[inline]
pub fn type_slot(t: VarType) -> usize {
    match t {
        VarType::Real => 0,
        VarType::Integer => 1,
        VarType::Boolean => 2,
        VarType::String => 3,
    }
}

/// FMI name of a type, for messages.
pub fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

impl Described {
    /// Index a description.
    pub fn new(md: ModelDescription) -> Described {
        let guid = modeldesc::guid_of(&md);
        let mut index: [Vec<Option<usize>>; 4] = Default::default();
        let mut table_error = None;
        for (i, v) in md.variables.iter().enumerate() {
            let t = v.kind.var_type();
            let vr = v.value_reference as usize;
            if let Some(slot) = index.get_mut(type_slot(t)) {
                if slot.len() <= vr {
                    slot.resize(vr + 1, None);
                }
                if let Some(cell) = slot.get_mut(vr) {
                    if let Some(prev) = *cell {
                        let prev_name = md
                            .variables
                            .get(prev)
                            .map(|p| p.name.as_str())
                            .unwrap_or("?");
                        table_error.get_or_insert(format!(
                            "value reference {vr} is declared twice for type {}: \"{prev_name}\" and \"{}\"",
                            type_name(t),
                            v.name
                        ));
                    } else {
                        *cell = Some(i);
                    }
                }
            }
        }
        let access = index.each_ref().map(|ix| access::table(&md, ix));
        Described {
            md,
            guid,
            index,
            access,
            table_error,
            xml: OnceLock::new(),
        }
    }

    /// `modelDescription.xml` (GUID filled) as a process-static C string.
    pub fn xml(&self) -> &CStr {
        self.xml.get_or_init(|| {
            let mut md = self.md.clone();
            md.guid = self.guid.clone();
            crate::log::c_text(&modeldesc::to_xml(&md))
        })
    }

    /// The variable of type `t` with value reference `vr`.
    pub fn var(&self, t: VarType, vr: u32) -> Option<&ScalarVariable> {
        let i = (*self.index.get(type_slot(t))?.get(vr as usize)?)?;
        self.md.variables.get(i)
    }

    /// The set/get checks of type `t`, entry `vr` for each value reference up to the largest
    /// declared (an index past it, or an entry not `known`, is no variable).
    #[inline]
    pub fn access(&self, t: VarType) -> &[Access] {
        self.access
            .get(type_slot(t))
            .map(Vec::as_slice)
            .unwrap_or(&[])
    }

    /// Number of value-reference slots of a type (max vr + 1).
    pub fn slots(&self, t: VarType) -> usize {
        self.index.get(type_slot(t)).map(|v| v.len()).unwrap_or(0)
    }

    /// Declared log category names.
    pub fn category_names(&self) -> Vec<String> {
        self.md
            .log_categories
            .iter()
            .map(|c| c.name.clone())
            .collect()
    }
}

static CACHE: OnceLock<Mutex<HashMap<TypeId, &'static Described>>> = OnceLock::new();

/// The cached description of model type `M` (computed on first use; may panic only if the
/// model's `description()` panics, which callers run under `catch_unwind`).
pub fn described<M: Model>() -> &'static Described {
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    let key = TypeId::of::<M>();
    if let Some(d) = cache.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
        return d;
    }
    // Computed outside the lock: a panicking description() must not poison the cache.
    let d: &'static Described = Box::leak(Box::new(Described::new(M::description())));
    cache
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .entry(key)
        .or_insert(d)
}
