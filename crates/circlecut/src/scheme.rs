//! [`Scheme`]: an immutable, named subdivision scheme with its parameter values.

use crate::error::Error;
use crate::lian3::Lian3;
use crate::lian4::Lian4;
use crate::linear::{self, LinearScheme};
use crate::local::{level_len, refine_local, Level, LocalRule, LOCAL_PADDING};
use crate::nasri::Nasri;
use crate::ratbez::RatBez;
use crate::registry::{lookup, Preserves, SchemeInfo};
use crate::sabin_dodgson::SabinDodgson;
use crate::{Padding, Phantom, Point, Topology};

/// A subdivision scheme: a built-in one from the registry with parameter values, or a user's linear
/// rule. Changing a parameter makes a new scheme ([`Scheme::with_param`]).
///
/// ```
/// use circlecut::Scheme;
/// let tight = Scheme::by_name("lian4")?.with_param("kappa", 0.9)?;
/// assert_eq!(tight.param("kappa"), Some(0.9));
/// assert!(Scheme::by_name("lian4")?.with_param("kappa", 0.0).is_err());
/// # Ok::<(), circlecut::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Scheme {
    name: String,
    /// The registry entry of a built-in scheme.
    builtin: Option<&'static SchemeInfo>,
    params: Vec<(&'static str, f64)>,
    kind: Kind,
}

#[derive(Clone, Debug, PartialEq)]
enum Kind {
    Linear(LinearScheme),
    Lian4(Lian4),
    RatBez,
    Nasri,
    Lian3(Lian3<true>),
    Lian3b(Lian3<false>),
    SabinDodgson,
}

impl Scheme {
    /// The built-in scheme `name` with its default parameters.
    pub fn by_name(name: &str) -> Result<Scheme, Error> {
        let info = lookup(name).ok_or_else(|| Error::UnknownScheme { name: name.to_string() })?;
        let params: Vec<_> = info.params.iter().map(|p| (p.name, p.default)).collect();
        Ok(Scheme { name: info.name.to_string(), builtin: Some(info), kind: build(info.name, &params)?, params })
    }

    /// A user-defined linear scheme.
    pub fn linear(name: &str, rule: LinearScheme) -> Scheme {
        Scheme { name: name.to_string(), builtin: None, params: Vec::new(), kind: Kind::Linear(rule) }
    }

    /// The same scheme with one parameter changed; the value is checked against its range.
    pub fn with_param(&self, name: &str, value: f64) -> Result<Scheme, Error> {
        let info = self.info();
        let Some(param) = info.and_then(|i| i.params.iter().find(|p| p.name == name)) else {
            let known = info.map(|i| i.params.iter().map(|p| p.name).collect()).unwrap_or_default();
            return Err(Error::UnknownParameter { scheme: self.name.clone(), name: name.to_string(), known });
        };
        if !param.range.contains(value) {
            return Err(Error::BadParameter {
                scheme: self.name.clone(),
                name: name.to_string(),
                value,
                expected: param.range.as_str(),
            });
        }
        let mut params = self.params.clone();
        for entry in params.iter_mut().filter(|(n, _)| *n == name) {
            entry.1 = value;
        }
        Ok(Scheme { name: self.name.clone(), builtin: self.builtin, kind: build(&self.name, &params)?, params })
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    /// Parameter values, in the registry's order.
    pub fn params(&self) -> &[(&'static str, f64)] {
        &self.params
    }

    pub fn param(&self, name: &str) -> Option<f64> {
        self.params.iter().find(|(n, _)| *n == name).map(|&(_, v)| v)
    }

    /// Registry metadata; `None` for a user-defined scheme.
    pub fn info(&self) -> Option<&'static SchemeInfo> {
        self.builtin
    }

    pub fn arity(&self) -> usize {
        match &self.kind {
            Kind::Linear(rule) => rule.arity(),
            Kind::Lian3(_) => 3,
            _ => 2,
        }
    }

    /// Output points attached to each vertex (before the edge points): 0 for corner cutting.
    pub fn vertex_slots(&self) -> usize {
        match &self.kind {
            Kind::Linear(rule) => rule.vertex_slots(),
            Kind::Lian3(_) => Lian3::<true>::VERTEX_SLOTS,
            Kind::SabinDodgson => SabinDodgson::VERTEX_SLOTS,
            _ => 0,
        }
    }

    pub fn is_linear(&self) -> bool {
        matches!(self.kind, Kind::Linear(_))
    }

    /// The input points are among the output points.
    pub fn is_interpolating(&self) -> bool {
        match (&self.kind, self.info()) {
            (_, Some(info)) => info.interpolating,
            (Kind::Linear(rule), None) => rule.vertex_slots() > 0 && rule.rules()[0] == [(0, 1.0)],
            _ => false,
        }
    }

    pub fn preserves(&self) -> Preserves {
        self.info().map_or(Preserves::Nothing, |i| i.preserves)
    }

    /// The linear masks, for a linear scheme.
    pub fn linear_rule(&self) -> Option<&LinearScheme> {
        match &self.kind {
            Kind::Linear(rule) => Some(rule),
            _ => None,
        }
    }

    /// How an open polygon's missing neighbours are made up (spec §5).
    pub fn phantom(&self) -> Phantom {
        if self.is_linear() {
            Phantom::Straight
        } else {
            Phantom::Mirror
        }
    }

    pub fn padding(&self) -> Padding {
        match &self.kind {
            Kind::Linear(rule) => rule.padding(),
            _ => LOCAL_PADDING,
        }
    }

    /// Points one level makes from `n`; `None` on overflow.
    pub fn level_len(&self, n: usize, topology: Topology) -> Option<usize> {
        level_len(self.arity(), self.vertex_slots(), n, topology)
    }

    /// One level into `out`, exactly `level_len(n)` points long, each mapped out of the level's frame
    /// as it is stored.
    pub(crate) fn refine(&self, level: &Level, out: &mut [Point]) {
        match &self.kind {
            Kind::Linear(rule) => rule.refine(level, out),
            Kind::Lian4(rule) => refine_local(rule, level, out),
            Kind::RatBez => refine_local(&RatBez, level, out),
            Kind::Nasri => refine_local(&Nasri, level, out),
            Kind::Lian3(rule) => refine_local(rule, level, out),
            Kind::Lian3b(rule) => refine_local(rule, level, out),
            Kind::SabinDodgson => refine_local(&SabinDodgson, level, out),
        }
    }
}

/// The rule of built-in scheme `name` for these (already checked) parameter values.
fn build(name: &str, params: &[(&'static str, f64)]) -> Result<Kind, Error> {
    let get = |key: &str| params.iter().find(|(n, _)| *n == key).map(|&(_, v)| v).unwrap_or(f64::NAN);
    let linear = |rules: Vec<Vec<(i32, f64)>>| LinearScheme::new(rules.len(), rules, None).map(Kind::Linear);
    match name {
        "chaikin" => linear(linear::chaikin()),
        "dlg4" => linear(linear::dlg4(get("w"))),
        "quintic" => linear(linear::quintic()),
        "quartic3" => linear(linear::quartic3()),
        "lian4" => Ok(Kind::Lian4(Lian4 { kappa: get("kappa"), eps: get("eps") })),
        "ratbez" => Ok(Kind::RatBez),
        "nasri" => Ok(Kind::Nasri),
        "lian3" => Ok(Kind::Lian3(Lian3 { w: get("w") })),
        "lian3b" => Ok(Kind::Lian3b(Lian3 { w: get("w") })),
        "sabin_dodgson" => Ok(Kind::SabinDodgson),
        _ => Err(Error::UnknownScheme { name: name.to_string() }),
    }
}
