//! The ADAMS `.tir` property file: reading (sections, `KEY = value`, comments, units checked),
//! validation of the coefficients and their ISO signs, and writing back bit for bit.

use super::MagicFormula;
use crate::foundation::error::{Error, InFile, Result, check_positive};
use crate::foundation::io::{read_text, write_text};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

impl MagicFormula {
    /// Checks the parameters: positive F_z0, R_0, relaxation lengths, VXLOW and PKY2, finite
    /// coefficients, and ISO signs: `K_x(F_z0) > 0`, `K_yα(F_z0) < 0`. Ranges: every scaling
    /// factor in [`SCALING_RANGE`] (those that may switch a term off also 0); the shape factors
    /// PCX1, PCY1 in (0, 2] (in `D sin(C atan(B x))` the force at full sliding, `D sin(C π/2)`,
    /// turns against the slip for C > 2); the friction `|μ(F_z0)|` = `|PDX1| λ_μx`, `|PDY1| λ_μy` in
    /// [`FRICTION_RANGE`]; the stiffnesses per load `K_x(F_z0) / F'_z0` and
    /// `|K_yα(F_z0)| / F'_z0` in [`STIFFNESS_PER_LOAD_RANGE`] (per unit slip, per rad). Keys are
    /// the `.tir` names ([`Error::Invalid`]: the reader names the file).
    pub fn validate(&self) -> Result<()> {
        // Scaling factors multiply a coefficient: those of a load, friction, stiffness, shape or
        // curvature must be > 0 (a negative one flips a sign convention, which the ISO checks
        // below cannot all see: a negative LMUY with LKY gives the same forces as |LMUY|); those
        // of a shift, camber or combined-slip term may be 0, which switches the term off.
        let factors = [
            ("LFZO", self.lfzo, true),
            ("LCX", self.lcx, true),
            ("LMUX", self.lmux, true),
            ("LEX", self.lex, true),
            ("LKX", self.lkx, true),
            ("LCY", self.lcy, true),
            ("LMUY", self.lmuy, true),
            ("LEY", self.ley, true),
            ("LKY", self.lky, true),
            ("LHX", self.lhx, false),
            ("LVX", self.lvx, false),
            ("LGAX", self.lgax, false),
            ("LHY", self.lhy, false),
            ("LVY", self.lvy, false),
            ("LGAY", self.lgay, false),
            ("LXAL", self.lxal, false),
            ("LYKA", self.lyka, false),
            ("LVYKA", self.lvyka, false),
        ];
        let [lo, hi] = SCALING_RANGE;
        for (key, value, strictly_positive) in factors {
            let key = format!("SCALING_COEFFICIENTS.{key}");
            if strictly_positive {
                if !(value.is_finite() && (lo..=hi).contains(&value)) {
                    let reason = format!("a scaling factor must lie in [{lo}, {hi}], got {value}");
                    return Err(Error::invalid(key, reason));
                }
            } else if !(value == 0.0 || (lo..=hi).contains(&value)) {
                let reason = format!("a scaling factor must be 0 (its term off) or lie in [{lo}, {hi}], got {value}");
                return Err(Error::invalid(key, reason));
            }
        }
        for (key, c) in [("LONGITUDINAL_COEFFICIENTS.PCX1", self.pcx1), ("LATERAL_COEFFICIENTS.PCY1", self.pcy1)] {
            if !(c.is_finite() && c > 0.0 && c <= 2.0) {
                return Err(Error::invalid(
                    key,
                    format!(
                        "the shape factor C must lie in (0, 2], got {c}: above 2 the force at full sliding, D sin(C pi/2), has the wrong sign"
                    ),
                ));
            }
        }
        check_positive("LATERAL_COEFFICIENTS.PKY2", self.pky2)?;
        check_positive("VERTICAL.FNOMIN", self.fz0_n)?;
        check_positive("DIMENSION.UNLOADED_RADIUS", self.unloaded_radius_m)?;
        check_positive("MODEL.VXLOW", self.vx_low_m_s)?;
        check_positive("LONGITUDINAL_COEFFICIENTS.PTX1 (relaxation length)", self.relaxation_length_x_m)?;
        check_positive("LATERAL_COEFFICIENTS.PTY1 (relaxation length)", self.relaxation_length_y_m)?;
        for (section, key, value, _) in self.coefficients() {
            if !value.is_finite() {
                return Err(Error::invalid(format!("{section}.{key}"), format!("must be finite, got {value}")));
            }
        }
        let [lo, hi] = FRICTION_RANGE;
        for (key, d1, scale) in [
            ("LONGITUDINAL_COEFFICIENTS.PDX1", self.pdx1, self.lmux),
            ("LATERAL_COEFFICIENTS.PDY1", self.pdy1, self.lmuy),
        ] {
            let mu = (d1 * scale).abs();
            if !(lo..=hi).contains(&mu) {
                return Err(Error::invalid(
                    key,
                    format!(
                        "the friction coefficient at FNOMIN, |{d1}| x {scale} = {mu}, must lie in [{lo}, {hi}] (no tyre grips with less or more)"
                    ),
                ));
            }
        }
        let fz0 = self.fz0_n * self.lfzo;
        let kx = self.slip_stiffness_n(fz0);
        if kx.is_nan() || kx <= 0.0 {
            return Err(Error::invalid(
                "LONGITUDINAL_COEFFICIENTS.PKX1",
                format!(
                    "slip stiffness K_x at FNOMIN is {kx} N; ISO 8855 needs it positive (driving slip pushes forward)"
                ),
            ));
        }
        let ky = -self.cornering_stiffness_n_per_rad(fz0);
        if ky.is_nan() || ky >= 0.0 {
            return Err(Error::invalid(
                "LATERAL_COEFFICIENTS.PKY1",
                format!(
                    "K_y = dF_y/dalpha at FNOMIN is {ky} N/rad; ISO 8855 (TYDEX W-axis) needs it negative, \
                     so this file seems to use another sign convention"
                ),
            ));
        }
        // The signs are right (NaN is refused above); now the magnitudes.
        let [lo, hi] = STIFFNESS_PER_LOAD_RANGE;
        for (key, name, unit, k) in [
            ("LONGITUDINAL_COEFFICIENTS.PKX1", "K_x", "", kx / fz0),
            ("LATERAL_COEFFICIENTS.PKY1", "|K_y|", "/rad", -ky / fz0),
        ] {
            if !(lo..=hi).contains(&k) {
                return Err(Error::invalid(
                    key,
                    format!(
                        "{name} / F'_z0 at FNOMIN is {k}{unit}; it must lie in [{lo}, {hi}]{unit} (tyres have about 10 to 30)"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The parameters as an ADAMS PAC2002 property file (SI units, ISO signs), with every
    /// coefficient. [`read_tir`] reads it back identically. The relaxation lengths are written as
    /// load-independent PAC2002 terms: `PTX1 = σ_κ / R_0`, `PTX2 = PTX3 = 0`,
    /// `PTY1 = σ_α / (R_0 LFZO)`, `PTY2 = 1`, so other PAC2002 tools get the same lengths at
    /// F_z0, and load dependence from the PAC2002 structure.
    pub fn to_tir(&self) -> String {
        let r0 = self.unloaded_radius_m;
        let ptx1 = invert_exactly(self.relaxation_length_x_m, self.relaxation_length_x_m / r0, |p| sigma_x(p, r0, 1.0));
        let pty1 = invert_exactly(self.relaxation_length_y_m, self.relaxation_length_y_m / (r0 * self.lfzo), |p| {
            sigma_y(p, 1.0, r0, self.lfzo, 1.0)
        });
        let mut s = String::new();
        let section = |s: &mut String, name: &str| {
            let _ = writeln!(s, "${:-<70}{}", "", name.to_ascii_lowercase());
            let _ = writeln!(s, "[{name}]");
        };
        let line = |s: &mut String, key: &str, value: &str, comment: &str| {
            if comment.is_empty() {
                let _ = writeln!(s, "{key:<26}= {value}");
            } else {
                let _ = writeln!(s, "{key:<26}= {value:<24}$ {comment}");
            }
        };
        s.push_str("[MDI_HEADER]\n");
        line(&mut s, "FILE_TYPE", "'tir'", "tyre property file");
        line(&mut s, "FILE_VERSION", "3.0", "ADAMS property file version");
        line(&mut s, "FILE_FORMAT", "'ASCII'", "plain text");
        s.push_str("! : TIRE_VERSION :  PAC2002\n");
        s.push_str("! : COMMENT :       Magic Formula tyre written by ridelab (src/tyre.rs)\n");
        s.push_str("! : COMMENT :       ISO 8855 / TYDEX W-axis signs, SI units\n");
        s.push_str("! : COMMENT :       ridelab uses the relaxation lengths PTX1 R0 and PTY1 R0 at every load\n");
        section(&mut s, "UNITS");
        line(&mut s, "LENGTH", "'meter'", "");
        line(&mut s, "FORCE", "'newton'", "");
        line(&mut s, "ANGLE", "'radian'", "");
        line(&mut s, "MASS", "'kg'", "");
        line(&mut s, "TIME", "'second'", "");
        section(&mut s, "MODEL");
        line(&mut s, "PROPERTY_FILE_FORMAT", "'PAC2002'", "MF 5.2 equations");
        line(&mut s, "USE_MODE", "14", "combined slip with relaxation");
        line(&mut s, "VXLOW", &number(self.vx_low_m_s), "Lower speed bound of slip calculation (m/s)");
        section(&mut s, "DIMENSION");
        line(&mut s, "UNLOADED_RADIUS", &number(r0), "Free tyre radius R0 (m)");
        section(&mut s, "VERTICAL");
        line(&mut s, "FNOMIN", &number(self.fz0_n), "Nominal wheel load Fz0 (N)");
        let coefficients = self.coefficients();
        for name in SECTIONS {
            section(&mut s, name);
            for (_, key, value, doc) in coefficients.iter().filter(|c| c.0 == name) {
                line(&mut s, key, &number(*value), doc.trim());
            }
            match name {
                "SCALING_COEFFICIENTS" => {
                    line(&mut s, "LSGKP", "1", "Scale factor of the longitudinal relaxation length");
                    line(&mut s, "LSGAL", "1", "Scale factor of the lateral relaxation length");
                }
                "LONGITUDINAL_COEFFICIENTS" => {
                    line(&mut s, "PTX1", &number(ptx1), "Longitudinal relaxation length sigma_kappa/R0 at Fz0");
                    line(&mut s, "PTX2", "0", "Variation of sigma_kappa/R0 with load");
                    line(&mut s, "PTX3", "0", "Exponent of sigma_kappa/R0 with load");
                }
                _ => {
                    line(&mut s, "PTY1", &number(pty1), "Peak lateral relaxation length sigma_alpha/R0");
                    line(&mut s, "PTY2", "1", "Load Fz/Fz0 at which sigma_alpha peaks");
                }
            }
        }
        s
    }

    /// Writes [`MagicFormula::to_tir`] to `path`.
    pub fn write_tir(&self, path: &Path) -> Result<()> {
        write_text(path, &self.to_tir())
    }
}

/// Range of the scaling factors λ (the `L*` of `[SCALING_COEFFICIENTS]`): a factor scales a
/// measured coefficient to another road or tyre state, by at most a thousand either way.
pub const SCALING_RANGE: [f64; 2] = [1e-3, 1e3];

/// Range of the tyre-road friction coefficient at the nominal load, `|μ(F_z0)|`: from ice
/// (about 0.05) to well above a racing slick on dry asphalt (about 2).
pub const FRICTION_RANGE: [f64; 2] = [0.05, 5.0];

/// Range of a slip or cornering stiffness per unit load at the nominal load, `K(F_z0) / F'_z0`
/// (per unit slip, per rad): car and van tyres have about 10 to 30 (the shipped files 15 to 22),
/// a thousand is no tyre.
pub const STIFFNESS_PER_LOAD_RANGE: [f64; 2] = [0.1, 1000.0];

/// The coefficient sections, in file order.
const SECTIONS: [&str; 3] = ["SCALING_COEFFICIENTS", "LONGITUDINAL_COEFFICIENTS", "LATERAL_COEFFICIENTS"];

/// Sections whose lines are parsed (`KEY = value`); all others are skipped whole.
const KNOWN_SECTIONS: [&str; 7] = [
    "MODEL",
    "UNITS",
    "DIMENSION",
    "VERTICAL",
    "SCALING_COEFFICIENTS",
    "LONGITUDINAL_COEFFICIENTS",
    "LATERAL_COEFFICIENTS",
];

/// PAC2002 σ_κ at F'_z0: `PTX1 R_0 λ_σκ`.
fn sigma_x(ptx1: f64, r0: f64, lsgkp: f64) -> f64 {
    ptx1 * r0 * lsgkp
}

/// PAC2002 σ_α at F'_z0, camber 0: `PTY1 sin(2 atan(1 / PTY2)) R_0 λ_Fz0 λ_σα`.
fn sigma_y(pty1: f64, pty2: f64, r0: f64, lfzo: f64, lsgal: f64) -> f64 {
    pty1 * (2.0 * (1.0 / pty2).atan()).sin() * r0 * lfzo * lsgal
}

/// The number within 8 ulps of a positive `guess` for which `f` gives exactly `target`, else
/// `guess`. It makes relaxation lengths survive `to_tir` -> `read_tir` bit for bit.
fn invert_exactly(target: f64, guess: f64, f: impl Fn(f64) -> f64) -> f64 {
    if !(guess.is_finite() && guess > 0.0) {
        return guess;
    }
    let bits = guess.to_bits();
    for d in 0..=8u64 {
        for b in [bits.saturating_add(d), bits.saturating_sub(d)] {
            let p = f64::from_bits(b);
            if p.is_finite() && f(p) == target {
                return p;
            }
        }
    }
    guess
}

/// A number in `.tir` text: shortest round-trip form, exponent notation for tiny or huge values.
fn number(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e9) { format!("{v:e}") } else { format!("{v}") }
}

/// The line without its comment: `$` or `!` outside single quotes starts one.
fn strip_comment(line: &str) -> &str {
    let mut quoted = false;
    for (i, ch) in line.char_indices() {
        match ch {
            '\'' => quoted = !quoted,
            '$' | '!' if !quoted => return &line[..i],
            _ => {}
        }
    }
    line
}

/// The `KEY = value` entries of the known sections of a `.tir` text, by (SECTION, KEY).
struct TirEntries<'a> {
    path: &'a Path,
    values: HashMap<(String, String), (usize, String)>,
}

impl<'a> TirEntries<'a> {
    fn parse(path: &'a Path, text: &str) -> Result<Self> {
        let mut values = HashMap::new();
        let mut section: Option<String> = None;
        for (i, raw) in text.lines().enumerate() {
            let n = i + 1;
            let line = strip_comment(raw).trim();
            if line.is_empty() {
                continue;
            }
            if let Some(rest) = line.strip_prefix('[') {
                let name = rest.strip_suffix(']').map(str::trim).filter(|s| !s.is_empty()).ok_or_else(|| {
                    Error::input(path, format!("line {n}"), format!("malformed section header `{line}`"))
                })?;
                section = Some(name.to_ascii_uppercase());
                continue;
            }
            let Some(current) = &section else {
                return Err(Error::input(
                    path,
                    format!("line {n}"),
                    format!("`{line}` comes before any [SECTION] header"),
                ));
            };
            if !KNOWN_SECTIONS.contains(&current.as_str()) {
                continue;
            }
            let (key, value) = line.split_once('=').ok_or_else(|| {
                Error::input(
                    path,
                    format!("line {n}"),
                    format!("expected `KEY = value` in [{current}], found `{line}`"),
                )
            })?;
            let key = key.trim().to_ascii_uppercase();
            let value = value.trim();
            if key.is_empty() || key.contains(char::is_whitespace) {
                return Err(Error::input(path, format!("line {n}"), format!("malformed key `{}`", key.trim())));
            }
            if value.is_empty() {
                return Err(Error::input(path, format!("line {n}: {key}"), "no value after `=`"));
            }
            if values.insert((current.clone(), key.clone()), (n, value.to_string())).is_some() {
                return Err(Error::input(path, format!("line {n}: {key}"), format!("given twice in [{current}]")));
            }
        }
        Ok(TirEntries { path, values })
    }

    /// The number at `[section] key`, if present.
    fn number(&self, section: &str, key: &str) -> Result<Option<f64>> {
        let Some((n, text)) = self.values.get(&(section.to_string(), key.to_string())) else {
            return Ok(None);
        };
        let parsed = text.parse::<f64>().ok().or_else(|| text.replace(['d', 'D'], "e").parse::<f64>().ok());
        match parsed {
            Some(v) if v.is_finite() => Ok(Some(v)),
            Some(_) => Err(Error::input(self.path, format!("line {n}: {key}"), format!("`{text}` is not finite"))),
            None => Err(Error::input(self.path, format!("line {n}: {key}"), format!("`{text}` is not a number"))),
        }
    }

    /// The number at `[section] key`, or an error naming the key.
    fn required(&self, section: &str, key: &str, what: &str) -> Result<f64> {
        self.number(section, key)?
            .ok_or_else(|| Error::input(self.path, format!("{section}.{key}"), format!("missing ({what})")))
    }

    /// The string at `[section] key` without its quotes, with its line, if present.
    fn string(&self, section: &str, key: &str) -> Option<(usize, String)> {
        self.values.get(&(section.to_string(), key.to_string())).map(|(n, text)| {
            let t = text.trim();
            let unquoted = t.strip_prefix('\'').and_then(|t| t.strip_suffix('\'')).unwrap_or(t);
            (*n, unquoted.trim().to_string())
        })
    }
}

/// Reads an ADAMS PAC2002 `.tir` property file; see [`parse_tir`].
pub fn read_tir(path: &Path) -> Result<MagicFormula> {
    let text = read_text(path)?;
    parse_tir(path, &text)
}

/// The coefficients without which the Magic Formula gives no usable tyre (a default of 0 would
/// be a tyre without grip or stiffness): shape factors C, peak factors D, stiffnesses K.
const REQUIRED_COEFFICIENTS: [(&str, &str, &str); 7] = [
    ("LONGITUDINAL_COEFFICIENTS", "PCX1", "the longitudinal shape factor PCX1"),
    ("LONGITUDINAL_COEFFICIENTS", "PDX1", "the longitudinal friction PDX1"),
    ("LONGITUDINAL_COEFFICIENTS", "PKX1", "the slip stiffness PKX1"),
    ("LATERAL_COEFFICIENTS", "PCY1", "the lateral shape factor PCY1"),
    ("LATERAL_COEFFICIENTS", "PDY1", "the lateral friction PDY1"),
    ("LATERAL_COEFFICIENTS", "PKY1", "the cornering stiffness PKY1"),
    ("LATERAL_COEFFICIENTS", "PKY2", "the cornering-stiffness load PKY2"),
];

/// Parses `.tir` text (`path` names it in errors). Format: `[SECTION]` headers, `KEY = value`
/// lines, comments from `$` or `!` (outside single quotes) to the end of the line, strings in
/// single quotes. Read: `[UNITS]` (must be SI: meter, newton, radian, second),
/// `[MODEL] PROPERTY_FILE_FORMAT` (PAC2002 or MF_05 when given; FITTYP 6x, i.e. MF 6.x, is
/// refused because its camber equations differ), `VXLOW` (default 1 m/s),
/// `[DIMENSION] UNLOADED_RADIUS`, `[VERTICAL] FNOMIN` (or `[MODEL] FNOMIN` in older files), and
/// every coefficient of [`MagicFormula`] in `[SCALING_COEFFICIENTS]`,
/// `[LONGITUDINAL_COEFFICIENTS]` and `[LATERAL_COEFFICIENTS]`. The relaxation lengths are the
/// PAC2002 values at F'_z0, `PTX1 R_0 LSGKP` and `PTY1 sin(2 atan(1/PTY2)) R_0 LFZO LSGAL`.
/// PTX2 and PTX3 vanish there, and the load dependence is not modelled. FNOMIN,
/// UNLOADED_RADIUS, PTX1, PTY1, PTY2 and the shape, friction and stiffness coefficients PCX1,
/// PDX1, PKX1, PCY1, PDY1, PKY1, PKY2 are required; other absent coefficients take their
/// defaults (0, scaling factors 1). Unknown keys and sections are ignored. A malformed line, a non-numeric value or a
/// duplicated key is an error naming the line and key. The result is checked by
/// [`MagicFormula::validate`].
pub fn parse_tir(path: &Path, text: &str) -> Result<MagicFormula> {
    let tir = TirEntries::parse(path, text)?;

    let units: [(&str, &[&str]); 4] = [
        ("LENGTH", &["meter", "meters", "metre", "metres", "m"]),
        ("FORCE", &["newton", "newtons", "n"]),
        ("ANGLE", &["radian", "radians", "rad"]),
        ("TIME", &["second", "seconds", "sec", "s"]),
    ];
    for (key, accepted) in units {
        if let Some((n, unit)) = tir.string("UNITS", key)
            && !accepted.contains(&unit.to_ascii_lowercase().as_str())
        {
            return Err(Error::input(
                path,
                format!("line {n}: {key}"),
                format!("unit `{unit}` is not supported; ridelab reads SI .tir files (`{}`)", accepted[0]),
            ));
        }
    }
    if let Some((n, format)) = tir.string("MODEL", "PROPERTY_FILE_FORMAT")
        && !["PAC2002", "MF_05"].contains(&format.to_ascii_uppercase().as_str())
    {
        return Err(Error::input(
            path,
            format!("line {n}: PROPERTY_FILE_FORMAT"),
            format!("`{format}` is not supported; ridelab evaluates PAC2002 (MF 5.2) equations"),
        ));
    }
    if let Some(fittyp) = tir.number("MODEL", "FITTYP")?
        && fittyp >= 60.0
    {
        return Err(Error::input(
            path,
            "MODEL.FITTYP",
            format!("{fittyp} (MF 6.x) is not supported; ridelab evaluates PAC2002 (MF 5.2) equations"),
        ));
    }

    let fz0 = match (tir.number("VERTICAL", "FNOMIN")?, tir.number("MODEL", "FNOMIN")?) {
        (Some(v), Some(m)) if v != m => {
            return Err(Error::input(path, "VERTICAL.FNOMIN", format!("{v} differs from [MODEL] FNOMIN {m}")));
        }
        (Some(v), _) | (None, Some(v)) => v,
        (None, None) => {
            return Err(Error::input(path, "VERTICAL.FNOMIN", "missing (nominal wheel load F_z0, N)"));
        }
    };
    let r0 = tir.required("DIMENSION", "UNLOADED_RADIUS", "free tyre radius R_0, m")?;
    let mut tyre = MagicFormula::with_defaults(fz0, r0, 0.0, 0.0);
    if let Some(v) = tir.number("MODEL", "VXLOW")? {
        tyre.vx_low_m_s = v;
    }
    let missing: Vec<&str> = REQUIRED_COEFFICIENTS
        .iter()
        .filter(|(section, key, _)| tir.string(section, key).is_none())
        .map(|(_, _, what)| *what)
        .collect();
    if !missing.is_empty() {
        let keys: Vec<&str> =
            REQUIRED_COEFFICIENTS.iter().filter(|(_, _, w)| missing.contains(w)).map(|(_, k, _)| *k).collect();
        return Err(Error::input(
            path,
            keys.join(", "),
            format!("missing: the Magic Formula needs {} (no default would give a usable tyre)", missing.join(", ")),
        ));
    }
    let keys: Vec<(&str, &str)> = tyre.coefficients().iter().map(|c| (c.0, c.1)).collect();
    for (section, key) in keys {
        if let Some(v) = tir.number(section, key)? {
            *tyre.coefficient_mut(section, key).expect("key from the coefficient table") = v;
        }
    }
    let lsgkp = tir.number("SCALING_COEFFICIENTS", "LSGKP")?.unwrap_or(1.0);
    let lsgal = tir.number("SCALING_COEFFICIENTS", "LSGAL")?.unwrap_or(1.0);
    let ptx1 = tir.required("LONGITUDINAL_COEFFICIENTS", "PTX1", "longitudinal relaxation length / R_0")?;
    let pty1 = tir.required("LATERAL_COEFFICIENTS", "PTY1", "lateral relaxation length / R_0")?;
    let pty2 = tir.required("LATERAL_COEFFICIENTS", "PTY2", "load of the peak lateral relaxation length / F_z0")?;
    check_positive("LATERAL_COEFFICIENTS.PTY2", pty2).in_file(path)?;
    tyre.relaxation_length_x_m = sigma_x(ptx1, r0, lsgkp);
    tyre.relaxation_length_y_m = sigma_y(pty1, pty2, r0, tyre.lfzo, lsgal);
    tyre.validate().in_file(path)?;
    Ok(tyre)
}
