// Written by tools/make_vectors.py (make vectors) from the core's registry: do not edit.
/** The core's registry of built-in schemes, its tolerances and its error messages. */

export type Preserves = "incircle" | "circumcircle" | "none";

/** The values a parameter may take: an interval, each end open or closed, whole numbers when `integer`. */
export interface ParamRange {
  readonly low: number;
  readonly high: number;
  readonly lowOpen: boolean;
  readonly highOpen: boolean;
  readonly integer: boolean;
  readonly text: string;
}

export interface ParamInfo {
  readonly name: string;
  readonly default: number;
  readonly range: ParamRange;
  readonly doc: string;
}

/** One weight of a linear mask: `weight + slope · w` at `offset` from vertex P_k (`w`: the scheme's parameter). */
export type Tap = readonly [offset: number, weight: number, slope: number];

export interface SchemeInfo {
  readonly name: string;
  readonly summary: string;
  readonly arity: number;
  readonly vertexSlots: number;
  readonly linear: boolean;
  readonly interpolating: boolean;
  readonly preserves: Preserves;
  readonly equations: string;
  readonly caveats: readonly string[];
  readonly evidence: readonly string[];
  readonly masks: readonly (readonly Tap[])[] | null;
  readonly params: readonly ParamInfo[];
}

export const VERSION = "0.1.0";

export const SCHEMES: readonly SchemeInfo[] = [
  {
    name: "chaikin",
    summary: "Chaikin's corner cutting: the quadratic B-spline, C1",
    arity: 2,
    vertexSlots: 0,
    linear: true,
    interpolating: false,
    preserves: "none",
    equations: "(1)-(2)",
    caveats: ["reproduces no circle: a regular polygon's curve is not round"],
    evidence: ["roundness"],
    masks: [
      [
        [0, 0.75, 0.0],
        [1, 0.25, 0.0],
      ],
      [
        [0, 0.25, 0.0],
        [1, 0.75, 0.0],
      ],
    ],
    params: [],
  },
  {
    name: "dlg4",
    summary: "Dyn-Levin-Gregory 4-point interpolating scheme, C1",
    arity: 2,
    vertexSlots: 1,
    linear: true,
    interpolating: true,
    preserves: "none",
    equations: "(3)-(4)",
    caveats: ["overshoots: the curve bulges past the control polygon's edges, most beside sharp corners"],
    evidence: ["overshoot"],
    masks: [
      [
        [0, 1.0, 0.0],
      ],
      [
        [-1, 0.0, -1.0],
        [0, 0.5, 1.0],
        [1, 0.5, 1.0],
        [2, 0.0, -1.0],
      ],
    ],
    params: [
      {
        name: "w",
        default: 0.0625,
        range: {
          low: 0.0,
          high: 1.0,
          lowOpen: true,
          highOpen: true,
          integer: false,
          text: "a number in (0, 1)",
        },
        doc: "tension w of the 4-point rule",
      },
    ],
  },
  {
    name: "quintic",
    summary: "binary scheme of the quintic B-spline N6, C4",
    arity: 2,
    vertexSlots: 1,
    linear: true,
    interpolating: false,
    preserves: "none",
    equations: "(5)-(6)",
    caveats: ["shrinks most: the curve stays far from the control polygon's corners (a third of a square's side)"],
    evidence: ["corner_gap"],
    masks: [
      [
        [-1, 0.1875, 0.0],
        [0, 0.625, 0.0],
        [1, 0.1875, 0.0],
      ],
      [
        [-1, 0.03125, 0.0],
        [0, 0.46875, 0.0],
        [1, 0.46875, 0.0],
        [2, 0.03125, 0.0],
      ],
    ],
    params: [],
  },
  {
    name: "quartic3",
    summary: "ternary scheme of the quartic B-spline N5, C3",
    arity: 3,
    vertexSlots: 1,
    linear: true,
    interpolating: false,
    preserves: "none",
    equations: "(7)-(9)",
    caveats: ["shrinks: the curve stays away from the control polygon's corners"],
    evidence: ["corner_gap"],
    masks: [
      [
        [-1, 0.18518518518518517, 0.0],
        [0, 0.6296296296296297, 0.0],
        [1, 0.18518518518518517, 0.0],
      ],
      [
        [-1, 0.06172839506172839, 0.0],
        [0, 0.5555555555555556, 0.0],
        [1, 0.37037037037037035, 0.0],
        [2, 0.012345679012345678, 0.0],
      ],
      [
        [-1, 0.012345679012345678, 0.0],
        [0, 0.37037037037037035, 0.0],
        [1, 0.5555555555555556, 0.0],
        [2, 0.06172839506172839, 0.0],
      ],
    ],
    params: [],
  },
  {
    name: "lian4",
    summary: "Lian's circular-invariant 4-point corner cutting, Chaikin where not locally convex",
    arity: 2,
    vertexSlots: 0,
    linear: false,
    interpolating: false,
    preserves: "incircle",
    equations: "(25)-(29)",
    caveats: ["G1 only on general data: the curvature jumps where neighbouring corners' circles meet"],
    evidence: ["curvature_jumps"],
    masks: null,
    params: [
      {
        name: "kappa",
        default: 1.0,
        range: {
          low: 0.0,
          high: Infinity,
          lowOpen: true,
          highOpen: true,
          integer: false,
          text: "a finite number > 0",
        },
        doc: "radius factor κ of eq. (28): the scaled circle stays tangent at the same foot point",
      },
      {
        name: "eps",
        default: 1e-12,
        range: {
          low: 0.0,
          high: 1.0,
          lowOpen: false,
          highOpen: true,
          integer: false,
          text: "a number in [0, 1)",
        },
        doc: "a vertex turns only when |sin θ| > eps; edges without two same-way turns take Chaikin's rule",
      },
    ],
  },
  {
    name: "ratbez",
    summary: "corner cutting induced by the rational quadratic Bezier circle arc",
    arity: 2,
    vertexSlots: 0,
    linear: false,
    interpolating: false,
    preserves: "none",
    equations: "(16)-(18)",
    caveats: ["not circular-invariant: where a polygon's turns differ (a scalene triangle) its curve leaves the incircle"],
    evidence: ["leaves_incircle"],
    masks: null,
    params: [],
  },
  {
    name: "nasri",
    summary: "biarc corner cutting of Nasri et al., as printed (asymmetric)",
    arity: 2,
    vertexSlots: 0,
    linear: false,
    interpolating: false,
    preserves: "none",
    equations: "(19)-(21)",
    caveats: ["asymmetric as printed: the reversed polygon gives another curve"],
    evidence: ["reversal"],
    masks: null,
    params: [],
  },
  {
    name: "lian3",
    summary: "Lian-Wang-Yang 3-point ternary interpolating scheme on circles through three vertices",
    arity: 3,
    vertexSlots: 1,
    linear: false,
    interpolating: true,
    preserves: "circumcircle",
    equations: "(22)",
    caveats: ["folds at w >= 1/4: an edge between two much shorter ones gets new points that cross", "does not settle on data with sharp reversals: on Alaska's 110m outline the distance between levels stays near 0.33 degrees from level 3 on, so a tolerance there is never reached"],
    evidence: ["folds", "not_settling"],
    masks: null,
    params: [
      {
        name: "w",
        default: 0.2,
        range: {
          low: 0.0,
          high: 1.0,
          lowOpen: true,
          highOpen: true,
          integer: false,
          text: "a number in (0, 1)",
        },
        doc: "tension w: where the parallel lines start on each edge",
      },
    ],
  },
  {
    name: "lian3b",
    summary: "Lian-Wang-Yang 3-point binary corner cutting on circles through three vertices",
    arity: 2,
    vertexSlots: 0,
    linear: false,
    interpolating: false,
    preserves: "circumcircle",
    equations: "(23)",
    caveats: ["does not settle on data with sharp reversals: on Alaska's 110m outline the distance between levels stays near 0.3 degrees from level 3 on, so a tolerance there is never reached"],
    evidence: ["not_settling"],
    masks: null,
    params: [
      {
        name: "w",
        default: 0.2,
        range: {
          low: 0.0,
          high: 1.0,
          lowOpen: true,
          highOpen: true,
          integer: false,
          text: "a number in (0, 1)",
        },
        doc: "tension w: where the parallel lines start on each edge",
      },
    ],
  },
  {
    name: "sabin_dodgson",
    summary: "Sabin-Dodgson circle-preserving 4-point interpolating scheme",
    arity: 2,
    vertexSlots: 1,
    linear: false,
    interpolating: true,
    preserves: "circumcircle",
    equations: "Sabin & Dodgson 2005 (not in the paper)",
    caveats: ["keeps samples of a circle on it only where consecutive samples are less than 180 degrees apart"],
    evidence: ["circle_gaps"],
    masks: null,
    params: [],
  },
  {
    name: "circle_spline",
    summary: "Lane-Riesenfeld with circle averages from the vertices: keeps circles through the points, curvature continuous",
    arity: 2,
    vertexSlots: 0,
    linear: false,
    interpolating: false,
    preserves: "circumcircle",
    equations: "Lipovetsky & Dyn 2016 circle average (not in the paper)",
    caveats: ["for points on the curve, not a control polygon: a polygon with an incircle does not become that circle", "where two normals are within 1e-8 radians of opposite (a hairpin) the average is the linear one"],
    evidence: ["not_incircle", "hairpin"],
    masks: null,
    params: [
      {
        name: "degree",
        default: 3.0,
        range: {
          low: 2.0,
          high: 7.0,
          lowOpen: false,
          highOpen: false,
          integer: true,
          text: "a whole number in 2 ... 7",
        },
        doc: "the B-spline degree m with linear averages: m - 1 averaging passes per level (3: cubic)",
      },
    ],
  },
  {
    name: "incircle_spline",
    summary: "Lane-Riesenfeld with circle averages from the incircle touch points: lian4's circles, curvature continuous",
    arity: 2,
    vertexSlots: 0,
    linear: false,
    interpolating: false,
    preserves: "incircle",
    equations: "Lipovetsky & Dyn 2016 circle average on lian4's steps 1-3 (not in the paper)",
    caveats: ["for a control polygon the curve touches: samples of a circle do not stay on it", "no corner cutter: where an edge's touch point and its neighbour's lie unevenly far from their corner, the curve passes beyond the edge", "where two normals are within 1e-8 radians of opposite (a hairpin) the average is the linear one"],
    evidence: ["off_circle", "beyond_edges", "hairpin"],
    masks: null,
    params: [
      {
        name: "degree",
        default: 3.0,
        range: {
          low: 2.0,
          high: 7.0,
          lowOpen: false,
          highOpen: false,
          integer: true,
          text: "a whole number in 2 ... 7",
        },
        doc: "the B-spline degree m with linear averages: m - 1 averaging passes per level (3: cubic)",
      },
    ],
  },
];

export const THRESHOLDS = {
  TURN_SINE: 1e-12,
  WEIGHT_SUM: 1e-12,
  VERTEX_SLOT_CENTROID: 1e-12,
  DEFAULT_MAX_POINTS: 50000000,
  MAX_LEVELS: 64,
  INCIRCLE_RESIDUAL: 1e-09,
  ZERO_LENGTH: 5.527147875260445e-76,
  FINEST_TOLERANCE: 1e-13,
  HAIRPIN: 1e-08,
  SLOWEST_DECAY: 0.25,
  SPAN_SHARE: 0.25,
  SEGMENT_SHARE: 0.8,
  UNSETTLED_DECAY: 0.9,
  UNSETTLED_LEVELS: 3,
  JOINT_ANGLE: 1e-09,
  STRAIGHT_ARC: 1e-10,
  WRITTEN_SHARE: 0.1,
} as const;

/** Every error kind of the core and its message: `{field}` stands for the field's text. */
export const MESSAGES = {
  non_finite: "point {index} has a non-finite coordinate ({x}, {y})",
  too_few_points: "{topology} polygon needs at least {needed} points, got {got}",
  bad_parameter: "{scheme}: parameter {name} = {value} is out of range, expected {expected}",
  unknown_parameter: "{scheme} has no parameter \"{name}\" ({known})",
  unknown_scheme: "unknown scheme \"{name}\" (known: {known})",
  bad_rule: "invalid linear rule: {reason}",
  too_many_levels: "levels = {levels} is too many: at most {max} (a float64 curve stops changing long before)",
  out_of_range: "output point {index} is beyond the float64 range: the input coordinates are too large",
  curve: "curve {index}: {error}",
  bad_offsets: "offsets[{index}]: {reason}",
  buffer_length: "the output buffer holds {got} points, the result has {expected}",
  too_many_points: "the output would have {size} points after {levels} levels, over the budget of {budget} points",
  allocation: "cannot allocate memory for {points} points ({bytes} bytes)",
  bad_value: "{name} = {value} is out of range, expected {expected}",
  interrupted: "stopped by the caller after {levels} levels",
  bad_corner: "corners: entry {entry} is {value}, not a vertex index of a curve of {points} points",
  too_fine: "tolerance {tolerance} is finer than float64 can show on a curve {extent} across (at least {finest}, {fraction} of it)",
  goal_over_budget: "{goal} is not reached within the point budget: level {level} would have {size} points, over the budget of {budget}",
  crosses: "smoothed, it crosses {other} (on_invalid='reduce' refines it less)",
  corners_need_ends: "corners cut a curve into pieces that keep their ends: keep_ends=False does not go with keep_corners or corners",
  not_settling: "tolerance {tolerance} is not reached: the levels do not settle (from one level to the next the curve moves {distance} at level {level}, as much as {levels} levels before)",
} as const;

export type ErrorKind = keyof typeof MESSAGES;
