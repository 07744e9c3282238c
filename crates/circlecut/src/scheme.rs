//! [`Scheme`]: an immutable, named subdivision scheme with its parameter values.

use std::sync::Arc;

use crate::error::Error;
use crate::registry::{lookup, Preserves, RuleSpec, SchemeInfo};
use crate::rules::lane_riesenfeld::{step_len, PairRule};
use crate::rules::linear::LinearScheme;
use crate::rules::{Level, Refine, LOCAL_PADDING};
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
#[derive(Clone)]
pub struct Scheme {
    name: String,
    /// The registry entry of a built-in scheme.
    builtin: Option<&'static SchemeInfo>,
    params: Vec<(&'static str, f64)>,
    rule: Rule,
}

#[derive(Clone)]
enum Rule {
    Linear(LinearScheme),
    Local(Arc<dyn Refine>),
    Pairs(Arc<dyn PairRule>),
}

impl Scheme {
    /// The built-in scheme `name` with its default parameters.
    pub fn by_name(name: &str) -> Result<Scheme, Error> {
        let info = lookup(name).ok_or_else(|| Error::UnknownScheme {
            name: name.to_string(),
            known: crate::registry().iter().map(|i| i.name).collect(),
        })?;
        let params: Vec<_> = info.params.iter().map(|p| (p.name, p.default)).collect();
        Ok(Scheme { name: info.name.to_string(), builtin: Some(info), rule: build(info, &params)?, params })
    }

    /// A user-defined linear scheme.
    pub fn linear(name: &str, rule: LinearScheme) -> Scheme {
        Scheme { name: name.to_string(), builtin: None, params: Vec::new(), rule: Rule::Linear(rule) }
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
        let rule = match info {
            Some(info) => build(info, &params)?,
            None => self.rule.clone(),
        };
        Ok(Scheme { name: self.name.clone(), builtin: self.builtin, rule, params })
    }

    /// The scheme's name (a registry name for a built-in one).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Parameter values, in the registry's order.
    pub fn params(&self) -> &[(&'static str, f64)] {
        &self.params
    }

    /// The value of the parameter `name`, if the scheme has it.
    pub fn param(&self, name: &str) -> Option<f64> {
        self.params.iter().find(|(n, _)| *n == name).map(|&(_, v)| v)
    }

    /// Registry metadata; `None` for a user-defined scheme.
    pub fn info(&self) -> Option<&'static SchemeInfo> {
        self.builtin
    }

    /// Points each edge of a closed polygon becomes per level.
    pub fn arity(&self) -> usize {
        match (&self.rule, self.builtin) {
            (Rule::Linear(rule), _) => rule.arity(),
            (Rule::Local(_), Some(info)) => info.arity,
            (Rule::Local(rule), None) => rule.slots().0 + rule.slots().1,
            (Rule::Pairs(_), _) => 2,
        }
    }

    /// Output points attached to each vertex (before the edge points): 0 for corner cutting.
    pub fn vertex_slots(&self) -> usize {
        match &self.rule {
            Rule::Linear(rule) => rule.vertex_slots(),
            Rule::Local(rule) => rule.slots().0,
            Rule::Pairs(_) => 0,
        }
    }

    /// Whether the scheme is linear (its rule is masks).
    pub fn is_linear(&self) -> bool {
        matches!(self.rule, Rule::Linear(_))
    }

    /// The input points are among the output points.
    pub fn is_interpolating(&self) -> bool {
        match (&self.rule, self.info()) {
            (_, Some(info)) => info.interpolating,
            (Rule::Linear(rule), None) => rule.vertex_slots() > 0 && rule.rules()[0] == [(0, 1.0)],
            _ => false,
        }
    }

    /// What the scheme keeps exactly: an incircle, a circumcircle, or nothing.
    pub fn preserves(&self) -> Preserves {
        self.info().map_or(Preserves::Nothing, |i| i.preserves)
    }

    /// The linear masks, for a linear scheme.
    pub fn linear_rule(&self) -> Option<&LinearScheme> {
        match &self.rule {
            Rule::Linear(rule) => Some(rule),
            Rule::Local(_) | Rule::Pairs(_) => None,
        }
    }

    /// The point-normal rule, for a scheme whose levels carry a normal with every point.
    pub(crate) fn pair_rule(&self) -> Option<&dyn PairRule> {
        match &self.rule {
            Rule::Pairs(rule) => Some(rule.as_ref()),
            _ => None,
        }
    }

    /// Whether a level's state is more than its points (a normal with each): the next level cannot be
    /// computed from the points of this one, only from the input again.
    pub fn carries_normals(&self) -> bool {
        matches!(self.rule, Rule::Pairs(_))
    }

    /// How an open polygon's missing neighbours are made up (docs/schemes.md, open polygons).
    pub fn phantom(&self) -> Phantom {
        if self.is_linear() {
            Phantom::Straight
        } else {
            Phantom::Mirror
        }
    }

    /// How many neighbours each side the rule reads.
    pub fn padding(&self) -> Padding {
        match &self.rule {
            Rule::Linear(rule) => rule.padding(),
            Rule::Local(_) | Rule::Pairs(_) => LOCAL_PADDING,
        }
    }

    /// Points one level makes from `n` (after the first: see [`Scheme::first_level_len`]); `None` on
    /// overflow.
    pub fn level_len(&self, n: usize, topology: Topology) -> Option<usize> {
        match &self.rule {
            Rule::Pairs(rule) => step_len(rule.degree(), n, topology),
            _ => crate::engine::level_len(self.arity(), self.vertex_slots(), n, topology),
        }
    }

    /// Points the first level makes from a polygon of `n` points: [`Scheme::level_len`], except for a
    /// point-normal scheme whose levels start from other pairs than the points (one per edge).
    pub fn first_level_len(&self, n: usize, topology: Topology) -> Option<usize> {
        match &self.rule {
            Rule::Pairs(rule) => step_len(rule.degree(), rule.initial_len(n, topology), topology),
            _ => self.level_len(n, topology),
        }
    }

    /// The fewest points a polygon needs for this scheme: the topology's, or more for a point-normal
    /// scheme of high degree on an open polygon (so that no level has fewer points than the one before).
    pub fn min_points(&self, topology: Topology) -> usize {
        match &self.rule {
            Rule::Pairs(rule) => rule.min_points(topology).max(topology.min_points()),
            _ => topology.min_points(),
        }
    }

    /// One level into `out`, exactly `level_len(n)` points long, each mapped out of the level's frame
    /// as it is stored.
    pub(crate) fn refine(&self, level: &Level, out: &mut [Point]) {
        match &self.rule {
            Rule::Linear(rule) => rule.refine(level, out),
            Rule::Local(rule) => rule.refine(level, out),
            // Point-normal levels run in `engine::pairs`, from pairs, never from one level's points.
            Rule::Pairs(_) => {}
        }
    }

    /// [`Refine::refine_inside`]: the points of some edges of a level's inside (nothing for a
    /// point-normal scheme, whose levels are not made from points).
    pub(crate) fn refine_inside(
        &self,
        ext: &[Point],
        edges: std::ops::Range<usize>,
        frame: crate::frame::Frame,
        stream: bool,
        part: &mut [Point],
    ) {
        match &self.rule {
            Rule::Linear(rule) => rule.refine_inside(ext, edges, frame, stream, part),
            Rule::Local(rule) => rule.refine_inside(ext, edges, frame, stream, part),
            Rule::Pairs(_) => {}
        }
    }
}

/// Two schemes are equal when they are the same built-in scheme with the same parameter values,
/// or user linear schemes with the same name and masks.
impl PartialEq for Scheme {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
            && self.builtin == other.builtin
            && self.params == other.params
            && self.linear_rule() == other.linear_rule()
    }
}

impl std::fmt::Debug for Scheme {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scheme").field("name", &self.name).field("params", &self.params).finish_non_exhaustive()
    }
}

/// The rule of built-in scheme `info` for these (already checked) parameter values.
fn build(info: &SchemeInfo, params: &[(&'static str, f64)]) -> Result<Rule, Error> {
    let values: Vec<f64> = params.iter().map(|&(_, v)| v).collect();
    match info.rule {
        RuleSpec::Linear(_) => {
            let masks = info.masks_with(&values).unwrap_or_default();
            LinearScheme::new(info.arity, masks, Some(info.vertex_slots)).map(Rule::Linear)
        }
        RuleSpec::Local(make) => Ok(Rule::Local(make(&values))),
        RuleSpec::Pairs(make) => Ok(Rule::Pairs(make(&values))),
    }
}
