//! SI unit definitions (FMI 2.0 sect. 2.2.2, `<UnitDefinitions>`) for the units this project
//! uses at FMU boundaries, with the display units an importer may show instead.
//!
//! A unit is named as in FMI/Modelica practice: products with `.`, quotients with `/`, powers
//! as trailing digits (`m/s2`, `N.m`, `kg.m2`, `N.s2/m2`), `"1"` for a dimensionless value.
//! `<BaseUnit>` gives the exponents of the SI base units and of `rad`; every unit here is
//! coherent SI (factor 1, offset 0). A display unit converts as
//! `value_display = factor * value_si + offset`.
//!
//! To add a unit, append a row to [`UNITS`]; [`crate::validate`] reports any unit a variable
//! uses that is not listed.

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

impl BaseUnit {
    /// A coherent SI unit (factor 1, offset 0) from exponents of kg, m, s, rad.
    pub const fn si(kg: i32, m: i32, s: i32, rad: i32) -> BaseUnit {
        BaseUnit {
            kg,
            m,
            s,
            a: 0,
            k: 0,
            mol: 0,
            cd: 0,
            rad,
            factor: 1.0,
            offset: 0.0,
        }
    }
    /// Same exponents (all eight), ignoring factor and offset.
    pub fn same_dimension(&self, other: &BaseUnit) -> bool {
        (
            self.kg, self.m, self.s, self.a, self.k, self.mol, self.cd, self.rad,
        ) == (
            other.kg, other.m, other.s, other.a, other.k, other.mol, other.cd, other.rad,
        )
    }
}

impl UnitDef {
    /// The display unit called `name`, if this unit declares it.
    pub fn display_unit(&self, name: &str) -> Option<&DisplayUnit> {
        self.display.iter().find(|d| d.name == name)
    }
}

const fn du(name: &'static str, factor: f64) -> DisplayUnit {
    DisplayUnit {
        name,
        factor,
        offset: 0.0,
    }
}

const DEG: f64 = 57.29577951308232; // 180/pi
const G0: f64 = 9.80665; // standard gravity, m/s2 (for the tonne-force display unit)

const fn u(name: &'static str, base: BaseUnit, display: &'static [DisplayUnit]) -> UnitDef {
    UnitDef {
        name,
        base,
        display,
    }
}

const fn si(kg: i32, m: i32, s: i32, rad: i32) -> BaseUnit {
    BaseUnit::si(kg, m, s, rad)
}

/// Every unit this project defines, sorted by name.
pub static UNITS: &[UnitDef] = &[
    u("1", si(0, 0, 0, 0), &[du("%", 100.0)]),
    u(
        "1/Pa",
        si(-1, 1, 2, 0),
        &[du("1/MPa", 1e6), du("1/bar", 1e5)],
    ),
    u("1/s", si(0, 0, -1, 0), &[]),
    u(
        "A",
        BaseUnit {
            a: 1,
            ..si(0, 0, 0, 0)
        },
        &[],
    ),
    u("Hz", si(0, 0, -1, 0), &[]),
    u("J", si(1, 2, -2, 0), &[du("kJ", 1e-3), du("MJ", 1e-6)]),
    u(
        "K",
        BaseUnit {
            k: 1,
            ..si(0, 0, 0, 0)
        },
        &[DisplayUnit {
            name: "degC",
            factor: 1.0,
            offset: -273.15,
        }],
    ),
    u(
        "N",
        si(1, 1, -2, 0),
        &[
            du("kN", 1e-3),
            du("MN", 1e-6),
            du("tf", 1.0 / (1000.0 * G0)),
        ],
    ),
    u(
        "N.m",
        si(1, 2, -2, 0),
        &[du("kN.m", 1e-3), du("MN.m", 1e-6)],
    ),
    u(
        "N.m.s/rad",
        si(1, 2, -1, -1),
        &[du("kN.m.s/rad", 1e-3), du("MN.m.s/rad", 1e-6)],
    ),
    u("N.m.s2", si(1, 2, 0, 0), &[du("kN.m.s2", 1e-3)]),
    u(
        "N.m/rad",
        si(1, 2, -2, -1),
        &[
            du("kN.m/rad", 1e-3),
            du("MN.m/rad", 1e-6),
            du("kN.m/deg", 1e-3 / DEG),
        ],
    ),
    u("N.s", si(1, 1, -1, 0), &[du("kN.s", 1e-3)]),
    u(
        "N.s/m",
        si(1, 0, -1, 0),
        &[du("kN.s/m", 1e-3), du("MN.s/m", 1e-6)],
    ),
    u("N.s2/m", si(1, 0, 0, 0), &[du("kN.s2/m", 1e-3)]),
    u("N.s2/m2", si(1, -1, 0, 0), &[du("kN.s2/m2", 1e-3)]),
    u(
        "N/m",
        si(1, 0, -2, 0),
        &[du("kN/m", 1e-3), du("MN/m", 1e-6)],
    ),
    u(
        "Pa",
        si(1, -1, -2, 0),
        &[du("kPa", 1e-3), du("MPa", 1e-6), du("bar", 1e-5)],
    ),
    u("Pa.s", si(1, -1, -1, 0), &[du("mPa.s", 1e3)]),
    u(
        "V",
        BaseUnit {
            a: -1,
            ..si(1, 2, -3, 0)
        },
        &[],
    ),
    u("W", si(1, 2, -3, 0), &[du("kW", 1e-3), du("MW", 1e-6)]),
    u("kg", si(1, 0, 0, 0), &[du("t", 1e-3)]),
    u("kg.m2", si(1, 2, 0, 0), &[du("t.m2", 1e-3)]),
    u("kg/m", si(1, -1, 0, 0), &[]),
    u("kg/m3", si(1, -3, 0, 0), &[du("t/m3", 1e-3)]),
    u("kg/s", si(1, 0, -1, 0), &[du("t/h", 3.6)]),
    u(
        "m",
        si(0, 1, 0, 0),
        &[du("mm", 1e3), du("cm", 1e2), du("km", 1e-3)],
    ),
    u(
        "m/s",
        si(0, 1, -1, 0),
        &[du("mm/s", 1e3), du("km/h", 3.6), du("kn", 3600.0 / 1852.0)],
    ),
    u(
        "m/s2",
        si(0, 1, -2, 0),
        &[du("mm/s2", 1e3), du("g", 1.0 / G0)],
    ),
    u("m2", si(0, 2, 0, 0), &[du("cm2", 1e4), du("mm2", 1e6)]),
    u("m2.s", si(0, 2, 1, 0), &[]),
    u("m2.s/rad", si(0, 2, 1, -1), &[]),
    u("m2/s", si(0, 2, -1, 0), &[du("mm2/s", 1e6)]),
    u("m3", si(0, 3, 0, 0), &[du("L", 1e3)]),
    u(
        "m3/(s.Pa)",
        si(-1, 4, 1, 0),
        &[du("L/(min.bar)", 6e4 * 1e5)],
    ),
    u("m3/Pa", si(-1, 4, 2, 0), &[du("L/bar", 1e3 * 1e5)]),
    u(
        "m3/rad",
        si(0, 3, 0, -1),
        &[
            du("L/rad", 1e3),
            du("cm3/rev", 1e6 * 2.0 * std::f64::consts::PI),
        ],
    ),
    u(
        "m3/s",
        si(0, 3, -1, 0),
        &[du("L/min", 6e4), du("L/s", 1e3), du("m3/h", 3.6e3)],
    ),
    u("rad", si(0, 0, 0, 1), &[du("deg", DEG)]),
    u("rad/m", si(0, -1, 0, 1), &[du("deg/m", DEG)]),
    u(
        "rad/s",
        si(0, 0, -1, 1),
        &[
            du("deg/s", DEG),
            du("rpm", 60.0 / (2.0 * std::f64::consts::PI)),
        ],
    ),
    u("rad/s2", si(0, 0, -2, 1), &[du("deg/s2", DEG)]),
    u(
        "s",
        si(0, 0, 1, 0),
        &[du("ms", 1e3), du("min", 1.0 / 60.0), du("h", 1.0 / 3600.0)],
    ),
];

/// The unit definition for an SI unit name, `None` if this project does not know it.
pub fn unit_def(name: &str) -> Option<UnitDef> {
    UNITS.iter().find(|u| u.name == name).cloned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_sorted_unique_and_coherent() {
        assert!(
            UNITS.windows(2).all(|w| w[0].name < w[1].name),
            "UNITS must be sorted by name, no duplicates"
        );
        for u in UNITS {
            assert_eq!((u.base.factor, u.base.offset), (1.0, 0.0), "{}", u.name);
            let mut seen = std::collections::BTreeSet::new();
            for d in u.display {
                assert!(
                    d.factor.is_finite() && d.factor > 0.0,
                    "{}: {}",
                    u.name,
                    d.name
                );
                assert!(
                    seen.insert(d.name),
                    "{}: display unit {} twice",
                    u.name,
                    d.name
                );
            }
        }
    }

    #[test]
    fn every_unit_the_fmus_use_is_defined_with_its_si_dimension() {
        for n in [
            "m", "rad", "s", "kg", "N", "Pa", "m/s", "rad/s", "m/s2", "rad/s2", "N.m", "kg.m2",
            "m2", "m3", "m3/s", "W", "N/m", "N.s/m", "N.s2/m2", "N.m.s2", "rad/m", "1/s", "Hz",
            "kg/m3", "m2/s", "1",
        ] {
            assert!(unit_def(n).is_some(), "{n}");
        }
        let dims = |n: &str| unit_def(n).unwrap().base;
        // N = kg.m/s2, Pa = N/m2, W = N.m/s
        assert_eq!(dims("N"), si(1, 1, -2, 0));
        assert!(dims("Pa").same_dimension(&si(1, -1, -2, 0)));
        assert!(dims("W").same_dimension(&si(1, 2, -3, 0)));
        let f = |n: &str, d: &str| unit_def(n).unwrap().display_unit(d).unwrap().factor;
        assert_eq!(f("rad", "deg"), 57.29577951308232);
        assert_eq!(f("Pa", "MPa"), 1e-6);
        assert_eq!(f("m3", "L"), 1000.0);
        assert_eq!(f("m3/s", "L/min"), 60000.0);
        assert_eq!(f("N", "kN"), 1e-3);
        assert!(unit_def("deg").is_none());
    }
}
