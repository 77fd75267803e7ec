//! The sheet's material, validated: an isotropic linear-elastic membrane in plane stress.

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// Rayleigh damping `D = mass M + stiffness K`.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Damping {
    /// Coefficient of the mass matrix, 1/s.
    pub mass: f64,
    /// Coefficient of the stiffness matrix, s.
    pub stiffness: f64,
}

impl Default for Damping {
    fn default() -> Self {
        Damping {
            mass: 0.0,
            stiffness: 0.0,
        }
    }
}

/// An isotropic membrane material in SI units.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Material {
    /// Young's modulus E, Pa (> 0).
    pub young: f64,
    /// Poisson ratio nu; an isotropic material needs -1 < nu < 0.5.
    pub poisson: f64,
    /// Density, kg/m³ (> 0).
    pub density: f64,
    /// Sheet thickness, m (> 0).
    pub thickness: f64,
    /// Bending stiffness, N·m (≥ 0; 0 models a pure membrane and costs nothing).
    pub bending: f64,
    /// Rayleigh damping.
    pub damping: Damping,
    /// The largest principal stress the sheet bears, Pa: where a step leaves an element
    /// above it, the sheet tears there (`Simulation::step`). `None` (the default): the
    /// sheet never tears, and no stress is computed.
    pub strength: Option<f64>,
}

impl Default for Material {
    /// Paper-like defaults (E = 100 kPa here keeps the default scene's steps stable at
    /// 60 Hz; see the presets for measured materials).
    fn default() -> Self {
        Material {
            young: 1.0e5,
            poisson: 0.3,
            density: 200.0,
            thickness: 0.001,
            bending: 0.0,
            damping: Damping::default(),
            strength: None,
        }
    }
}

fn positive(field: &str, value: f64, unit: &str) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::field(
            field,
            format!("must be positive and finite, got {value} {unit}"),
        ))
    }
}

fn non_negative(field: &str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::field(
            field,
            format!("must be non-negative and finite, got {value}"),
        ))
    }
}

impl Material {
    /// Check every field; the error names the first that is out of range.
    pub fn validate(&self) -> Result<()> {
        positive("young", self.young, "Pa")?;
        if !(self.poisson > -1.0 && self.poisson < 0.5) {
            return Err(Error::field(
                "poisson",
                format!(
                    "an isotropic material needs -1 < nu < 0.5, got {} (the thesis's wool, Table 4.1, gives 0.63, which no isotropic solid has)",
                    self.poisson
                ),
            ));
        }
        positive("density", self.density, "kg/m^3")?;
        positive("thickness", self.thickness, "m")?;
        non_negative("bending", self.bending)?;
        non_negative("damping.mass", self.damping.mass)?;
        non_negative("damping.stiffness", self.damping.stiffness)?;
        if let Some(strength) = self.strength {
            positive("strength", strength, "Pa")?;
        }
        Ok(())
    }

    /// The material after validation.
    pub fn validated(self) -> Result<Material> {
        self.validate().map(|()| self)
    }

    /// Office paper (80 g/m², 0.1 mm): E = 4 GPa, nu = 0.3, 800 kg/m³, bending stiffness
    /// from the plate formula `E t³ / 12 (1 - nu²)`. Copy paper's in-plane modulus lies
    /// between about 2 and 7 GPa depending on fibre direction (K. Niskanen (ed.), *Paper
    /// Physics*, 2nd ed., 2008); 4 GPa is a direction-averaged middle. Stiff: at 60 Hz it
    /// needs the implicit step, which is what this crate does.
    pub fn paper() -> Material {
        let (young, poisson, thickness) = (4.0e9, 0.3, 1.0e-4);
        Material {
            young,
            poisson,
            density: 800.0,
            thickness,
            bending: young * thickness.powi(3) / (12.0 * (1.0 - poisson * poisson)),
            damping: Damping {
                mass: 0.1,
                stiffness: 1e-4,
            },
            strength: None,
        }
    }

    /// A skin-like soft membrane for surgical scenes: E = 0.5 MPa, nu = 0.45 (nearly
    /// incompressible; an isotropic membrane needs nu < 0.5), 1100 kg/m³, 2 mm. Measured
    /// skin moduli span roughly 0.1 to 10 MPa with site, age and method; this is a
    /// mid-range value to start from, not a measurement.
    pub fn skin() -> Material {
        Material {
            young: 5.0e5,
            poisson: 0.45,
            density: 1100.0,
            thickness: 2.0e-3,
            bending: 0.0,
            damping: Damping {
                mass: 1.0,
                stiffness: 1e-3,
            },
            strength: None,
        }
    }

    /// The thesis's "wool" (Table 4.1) made consistent: its E = 3.1 GPa and density
    /// 1.3 g/cm³ are kept; its nu = 0.63 (impossible for an isotropic solid) and its shear
    /// modulus 0.51 GPa (which with that E implies nu = 2.04) are not, and nu = 0.3 is
    /// used instead. Thickness 1 mm (the table gives none).
    pub fn thesis_wool() -> Material {
        Material {
            young: 3.1e9,
            poisson: 0.3,
            density: 1300.0,
            thickness: 1.0e-3,
            bending: 0.0,
            damping: Damping::default(),
            strength: None,
        }
    }

    /// Shear modulus G = E / (2 (1 + nu)).
    pub fn shear_modulus(&self) -> f64 {
        self.young / (2.0 * (1.0 + self.poisson))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_wool_is_refused_naming_poisson() {
        let wool = Material {
            young: 3.1e9,
            poisson: 0.63,
            density: 1300.0,
            ..Material::default()
        };
        let err = wool.validate().unwrap_err();
        assert!(
            matches!(&err, Error::InvalidField { field, .. } if field == "poisson"),
            "{err}"
        );
    }

    #[test]
    fn presets_are_valid() {
        for m in [Material::paper(), Material::skin(), Material::thesis_wool()] {
            m.validate().unwrap();
        }
        let paper = Material::paper();
        assert!((paper.bending - 4e9 * 1e-12 / (12.0 * 0.91)).abs() < 1e-12);
    }

    #[test]
    fn each_bad_field_is_named() {
        type Spoil = fn(&mut Material);
        let cases: [(&str, Spoil); 5] = [
            ("young", |m| m.young = 0.0),
            ("poisson", |m| m.poisson = -1.0),
            ("density", |m| m.density = f64::NAN),
            ("thickness", |m| m.thickness = -1.0),
            ("damping.mass", |m| m.damping.mass = -0.1),
        ];
        for (name, spoil) in cases {
            let mut m = Material::default();
            spoil(&mut m);
            match m.validate() {
                Err(Error::InvalidField { field, .. }) => assert_eq!(field, name),
                other => panic!("{name}: {other:?}"),
            }
        }
        assert!(Material::default().validate().is_ok());
    }
}
