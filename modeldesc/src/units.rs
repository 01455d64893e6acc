//! SI unit definitions (FMI 2.0 sect. 2.2.2) for the units this project uses, with display units.
//! To be completed by the writer work: every unit used by a variable is emitted once.

/// Exponents of the SI base units plus factor/offset (FMI `<BaseUnit>`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
    pub factor: f64,
    pub offset: f64,
}

/// A display unit: value_display = factor * value_si + offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

/// One `<Unit>`.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    pub base: BaseUnit,
    pub display: &'static [DisplayUnit],
}

/// The unit definition for an SI unit name, `None` if this project does not know it.
pub fn unit_def(_name: &str) -> Option<UnitDef> {
    None
}
