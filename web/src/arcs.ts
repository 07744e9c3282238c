/** Arc splines: a polyline as segments and circular arcs, tangent-continuous at every joint, within a
 * tolerance of its points (docs/arcs.md). The core's arcs/ (primitive.rs, biarc.rs, mod.rs), operation
 * for operation, held to the golden vectors of tests/vectors/arcs/. */

import { asBool, asPoints, asPositive } from "./check.js";
import { fail, InputError } from "./errors.js";
import { frameAround, toLocal, toWorld } from "./frame.js";
import { circleTangent } from "./rules/circle_spline.js";
import { IncircleSpline } from "./rules/incircle_spline.js";
import { padded } from "./topology.js";
import { cross, dot, length, lengthSquared, lerp, type Point, scale, sub } from "./vec.js";

/** A segment, or an arc about `centre` turning by `sweep` radians (positive counter-clockwise). */
export type Piece =
  | { readonly kind: "line"; readonly start: Point; readonly end: Point }
  | { readonly kind: "arc"; readonly start: Point; readonly end: Point; readonly centre: Point; readonly sweep: number };

/** The largest tangent jump at a joint (radians) where pieces merge. */
export const JOINT_ANGLE = 1e-9;
const STRAIGHT = 1e-10;

const unit = (d: Point): Point => {
  const l = length(d);
  return l > 0 ? scale(d, 1 / l) : [1, 0];
};

function turned(r: Point, sweep: number): Point {
  const left = unit([-r[1], r[0]]);
  return sweep >= 0 ? left : [-left[0], -left[1]];
}

/** The arc leaving `start` along `tangent` and ending at `end`; a segment where it is straight. */
export function fromTangent(start: Point, tangent: Point, end: Point): Piece {
  const chord = sub(end, start);
  const along = dot(tangent, chord);
  const across = cross(tangent, chord);
  const sweep = 2 * Math.atan2(across, along);
  const ll = lengthSquared(chord);
  if (Math.abs(across) <= STRAIGHT * Math.sqrt(ll) || ll === 0) return { kind: "line", start, end };
  const curvature = (2 * across) / ll;
  const left: Point = [-tangent[1], tangent[0]];
  const k = 1 / curvature;
  return { kind: "arc", start, end, centre: [start[0] + left[0] * k, start[1] + left[1] * k], sweep };
}

export const startTangent = (p: Piece): Point => (p.kind === "line" ? unit(sub(p.end, p.start)) : turned(sub(p.start, p.centre), p.sweep));
export const endTangent = (p: Piece): Point => (p.kind === "line" ? unit(sub(p.end, p.start)) : turned(sub(p.end, p.centre), p.sweep));
export const radius = (p: Piece): number => (p.kind === "line" ? Number.NaN : length(sub(p.start, p.centre)));
const pieceLength = (p: Piece): number => (p.kind === "line" ? length(sub(p.end, p.start)) : radius(p) * Math.abs(p.sweep));

function segmentDistance(p: Point, a: Point, b: Point): number {
  const d = sub(b, a);
  const u = Math.max(Math.abs(d[0]), Math.abs(d[1]));
  let t = 0;
  if (u > 0) {
    const dn = scale(d, 1 / u);
    const pn = scale(sub(p, a), 1 / u);
    const raw = dot(pn, dn) / lengthSquared(dn);
    t = Number.isFinite(raw) ? Math.min(Math.max(raw, 0), 1) : dot(sub(p, a), d) > 0 ? 1 : 0;
  }
  const gap = sub(p, [a[0] + d[0] * t, a[1] + d[1] * t]);
  return Math.hypot(gap[0], gap[1]);
}

/** The distance from `p` to a piece. */
export function distance(piece: Piece, p: Point): number {
  if (piece.kind === "line") return segmentDistance(p, piece.start, piece.end);
  const r = sub(piece.start, piece.centre);
  const q = sub(p, piece.centre);
  let angle = Math.atan2(cross(r, q), dot(r, q)) * Math.sign(piece.sweep);
  if (angle < 0) angle += 2 * Math.PI;
  if (angle <= Math.abs(piece.sweep)) return Math.abs(length(q) - length(r));
  return Math.min(length(sub(p, piece.start)), length(sub(p, piece.end)));
}

/** The equal-tangent-length biarc from `p1` (tangent `t1`) to `p2` (tangent `t2`); null if none. */
export function biarc(p1: Point, t1: Point, p2: Point, t2: Point): [Piece, Piece] | null {
  const v = sub(p2, p1);
  const t: Point = [t1[0] + t2[0], t1[1] + t2[1]];
  const vv = lengthSquared(v);
  if (vv === 0) return null;
  const vt = dot(v, t);
  // 2 (1 − t1·t2) for unit tangents, without the cancellation of 1 − cos (the core's comment).
  const dt: Point = [t1[0] - t2[0], t1[1] - t2[1]];
  const denominator = lengthSquared(dt);
  if (denominator <= 1e-12 && Math.abs(dot(v, t2)) <= 1e-12 * Math.sqrt(vv)) {
    const joint: Point = [p1[0] + v[0] * 0.5, p1[1] + v[1] * 0.5];
    return [fromTangent(p1, t1, joint), fromTangent(joint, [-t1[0], -t1[1]], p2)];
  }
  const root = Math.sqrt(vt * vt + denominator * vv);
  const d = vt >= 0 ? vv / (vt + root) : (root - vt) / denominator;
  if (!(d > 0 && Number.isFinite(d))) return null;
  const q1: Point = [p1[0] + t1[0] * d, p1[1] + t1[1] * d];
  const q2: Point = [p2[0] - t2[0] * d, p2[1] - t2[1] * d];
  const joint = lerp(q1, q2, 0.5);
  const middle = sub(q2, q1);
  const ml = length(middle);
  const tm = ml > 0 ? scale(middle, 1 / ml) : t1;
  return [fromTangent(p1, t1, joint), fromTangent(joint, tm, p2)];
}

const angleBetween = (a: Point, b: Point): number => Math.abs(Math.atan2(cross(a, b), dot(a, b)));

interface Span {
  piece: Piece;
  first: number;
  last: number;
}

/** The pieces of one step of the fit, from point `first` to point `last`. */
interface Step {
  pieces: Piece[];
  first: number;
  last: number;
}

/** A state of the search: where the spline is after `count` pieces, and how it arrived. */
interface Node {
  step: Step | null;
  knot: number;
  tangent: Point;
  jumps: number;
  fallbacks: number;
  bends: number;
  parent: number;
  count: number;
}

class Fitter {
  constructor(
    readonly points: Point[],
    readonly tangents: Point[],
    readonly closed: boolean,
    readonly tolerance: number,
  ) {}

  point(i: number): Point {
    return this.points[i % this.points.length];
  }

  tangent(i: number): Point {
    return this.tangents[i % this.points.length];
  }

  covers(pieces: Piece[], first: number, last: number): boolean {
    for (let k = first; k <= last; k++) {
      const p = this.point(k);
      let best = Number.POSITIVE_INFINITY;
      for (const q of pieces) best = Math.min(best, distance(q, p));
      if (!(best <= this.tolerance)) return false;
    }
    return true;
  }

  biarcTo(i: number, tangent: Point, j: number): Piece[] | null {
    const pieces = biarc(this.point(i), tangent, this.point(j), this.tangent(j));
    return pieces && this.covers(pieces, i + 1, j) ? pieces : null;
  }

  arcTo(i: number, tangent: Point, j: number, closing: boolean): Piece[] | null {
    const arc = fromTangent(this.point(i), tangent, this.point(j));
    const sweepOk = arc.kind === "line" || Math.abs(arc.sweep) <= Math.PI;
    const arrives = !closing || angleBetween(endTangent(arc), this.tangent(j)) <= JOINT_ANGLE;
    return sweepOk && arrives && this.covers([arc], i + 1, j) ? [arc] : null;
  }

  /** The ends the search for the farthest good one found good, and the NEAR knots before it (the core's `reached`). */
  reached(i: number, reach: number, attempt: (j: number) => Piece[] | null): [number, Piece[]][] {
    const NEAR = 2;
    const first = attempt(i + 1);
    if (!first) return [];
    const good: [number, Piece[]][] = [[i + 1, first]];
    const tried = [i + 1];
    let bad: number | null = null;
    let step = 1;
    while (good[good.length - 1][0] < reach) {
      const j = Math.min(i + 2 * step, reach);
      tried.push(j);
      const found = attempt(j);
      if (found) good.push([j, found]);
      else {
        bad = j;
        break;
      }
      step *= 2;
    }
    if (bad !== null) {
      let best = good[good.length - 1][0];
      let high: number = bad;
      while (high - best > 1) {
        const mid: number = best + Math.floor((high - best) / 2);
        tried.push(mid);
        const found = attempt(mid);
        if (found) {
          best = mid;
          good.push([mid, found]);
        } else high = mid;
      }
    }
    good.sort((a, b) => b[0] - a[0]);
    const farthest = good[0][0];
    for (let j = farthest - 1; j >= Math.max(farthest - NEAR, i + 1); j--) {
      if (!tried.includes(j)) {
        const found = attempt(j);
        if (found) good.push([j, found]);
      }
    }
    good.sort((a, b) => b[0] - a[0]);
    return good;
  }

  /** The steps from point `i` leaving along `tangent`, and whether it fell back on the segment (the core's `steps_from`). */
  stepsFrom(i: number, tangent: Point, reach: number): [Step[], boolean] {
    const end = this.closed ? this.points.length : this.points.length - 1;
    const step = ([last, found]: [number, Piece[]]): Step => ({ pieces: found.filter((p) => pieceLength(p) > 0), first: i, last });
    const byArc = this.reached(i, reach, (j) => this.arcTo(i, tangent, j, this.closed && j === end));
    const byBiarc = this.reached(i, reach, (j) => this.biarcTo(i, tangent, j));
    const isLine = (j: number): boolean => fromTangent(this.point(i), tangent, this.point(j)).kind === "line";
    let byLine: [number, Piece[]][] = [];
    if (isLine(i + 1)) {
      byLine = this.reached(i, reach, (j) => (isLine(j) ? this.arcTo(i, tangent, j, this.closed && j === end) : null)).slice(0, 1);
    }
    const steps = [...byArc, ...byLine, ...byBiarc].map(step);
    if (steps.length === 0) return [[step([i + 1, [{ kind: "line", start: this.point(i), end: this.point(i + 1) }]])], true];
    return [steps, false];
  }

  /** The fewest pieces by a beam search over the states after each count of pieces (the core's `run`). */
  run(): Piece[] {
    const BEAM = 3;
    const SLACK = 4;
    const n = this.points.length;
    const end = this.closed ? n : n - 1;
    const nodes: Node[] = [{ step: null, knot: 0, tangent: this.tangent(0), jumps: 0, fallbacks: 0, bends: 0, parent: -1, count: 0 }];
    const layers: number[][] = [[0]];
    const flawed = (a: Node, b: Node): number => a.jumps - b.jumps || a.fallbacks - b.fallbacks;
    const off = (node: Node): number => angleBetween(node.tangent, this.tangent(node.knot));
    let first = -1;
    let best = -1;
    for (let c = 0; c < layers.length && (first < 0 || c <= first + SLACK); c++) {
      const layer = layers[c] ?? [];
      layers[c] = [];
      layer.sort(
        (a, b) =>
          nodes[b].knot - nodes[a].knot || flawed(nodes[a], nodes[b]) || nodes[a].bends - nodes[b].bends || off(nodes[a]) - off(nodes[b]),
      );
      const distinct = layer.filter((k, at) => at === 0 || nodes[layer[at - 1]].knot !== nodes[k].knot);
      distinct.sort((a, b) => flawed(nodes[a], nodes[b]) || nodes[b].knot - nodes[a].knot);
      const kept = distinct.slice(0, BEAM);
      kept.push(
        ...distinct
          .slice(BEAM)
          .filter((k) => off(nodes[k]) <= JOINT_ANGLE)
          .slice(0, BEAM),
      );
      for (const k of kept) {
        if (nodes[k].knot !== end) continue;
        const a = nodes[k];
        const b = best >= 0 ? nodes[best] : null;
        if (!b || flawed(a, b) < 0 || (flawed(a, b) === 0 && (a.count < b.count || (a.count === b.count && a.bends < b.bends)))) {
          if (first < 0) first = c;
          best = k;
        }
      }
      for (const parent of kept) {
        const from = nodes[parent];
        if (from.knot === end) continue;
        const reach = Math.min(end, from.knot + n - 1);
        const [children, fellBack] = this.stepsFrom(from.knot, from.tangent, reach);
        for (const step of children) {
          const jumped = step.pieces.length > 0 && angleBetween(startTangent(step.pieces[0]), from.tangent) > JOINT_ANGLE;
          const count = c + Math.max(1, step.pieces.length);
          const last = step.pieces[step.pieces.length - 1];
          nodes.push({
            step,
            knot: step.last,
            tangent: last ? endTangent(last) : this.tangent(step.last),
            jumps: from.jumps + (jumped ? 1 : 0),
            fallbacks: from.fallbacks + (fellBack ? 1 : 0),
            bends: from.bends + step.pieces.filter((p) => p.kind === "arc").length,
            parent,
            count,
          });
          while (layers.length <= count) layers.push([]);
          layers[count].push(nodes.length - 1);
        }
      }
    }
    const steps: Step[] = [];
    for (let at = best; at >= 0 && nodes[at].step; at = nodes[at].parent) {
      const step = nodes[at].step as Step;
      if (step.pieces.length) steps.push(step);
    }
    steps.reverse();
    const spans = steps.flatMap((s) => s.pieces.map((piece) => ({ piece, first: s.first, last: s.last })));
    const merged = this.merge(spans);
    return (this.closed ? (this.oneCircle(merged) ?? merged) : merged).map((s) => s.piece);
  }

  merge(spans: Span[]): Span[] {
    const out: Span[] = [];
    for (const span of spans) {
      const last = out[out.length - 1];
      if (last) {
        const a = last.piece;
        const b = span.piece;
        const joined = fromTangent(a.start, startTangent(a), b.end);
        const halfTurn = joined.kind === "line" || Math.abs(joined.sweep) <= Math.PI;
        if (halfTurn && angleBetween(endTangent(joined), endTangent(b)) <= JOINT_ANGLE && this.covers([joined], last.first, span.last)) {
          out[out.length - 1] = { piece: joined, first: last.first, last: span.last };
          continue;
        }
      }
      out.push(span);
    }
    return out;
  }

  oneCircle(spans: Span[]): Span[] | null {
    // Arcs only, all turning one way, once round; the circle fitted to the points decides (the core's comment).
    if (spans.length === 0) return null;
    let turning = 0;
    for (const s of spans) {
      if (s.piece.kind !== "arc") return null;
      turning += s.piece.sweep;
    }
    if (!spans.every((s) => s.piece.kind === "arc" && s.piece.sweep * turning > 0)) return null;
    if (Math.abs(Math.abs(turning) - 2 * Math.PI) > 1e-6) return null;
    const circle = circleOf(this.points);
    if (!circle) return null;
    const start = this.points[0];
    const opposite: Point = [circle[0] * 2 - start[0], circle[1] * 2 - start[1]];
    const half = turning < 0 ? -Math.PI : Math.PI;
    const halves: Piece[] = [
      { kind: "arc", start, end: opposite, centre: circle, sweep: half },
      { kind: "arc", start: opposite, end: start, centre: circle, sweep: half },
    ];
    return this.covers(halves, 0, this.points.length - 1) ? halves.map((piece) => ({ piece, first: 0, last: this.points.length })) : null;
  }
}

/** Kåsa's least-squares circle of points: its centre, null for collinear points. */
function circleOf(points: Point[]): Point | null {
  const n = points.length;
  let mx = 0;
  let my = 0;
  for (const p of points) {
    mx += p[0];
    my += p[1];
  }
  mx *= 1 / n;
  my *= 1 / n;
  let suu = 0;
  let suv = 0;
  let svv = 0;
  let suuu = 0;
  let svvv = 0;
  let suvv = 0;
  let svuu = 0;
  for (const p of points) {
    const u = p[0] - mx;
    const v = p[1] - my;
    suu += u * u;
    suv += u * v;
    svv += v * v;
    suuu += u * u * u;
    svvv += v * v * v;
    suvv += u * v * v;
    svuu += v * u * u;
  }
  const det = suu * svv - suv * suv;
  if (det === 0 || !Number.isFinite(det)) return null;
  const bu = 0.5 * (suuu + suvv);
  const bv = 0.5 * (svvv + svuu);
  return [mx + (bu * svv - bv * suv) / det, my + (suu * bv - suv * bu) / det];
}

/** The core's `estimate_tangents`: each point's circle through its neighbours, or where the circles
 * on either side agree with each other better than the middle one agrees with either, their mean. */
function estimateTangents(points: Point[], closed: boolean): Point[] {
  const ext = padded(points, closed, { before: 1, after: 1 }, "mirror");
  const middle = points.map((p, k) => circleTangent(ext[k], p, ext[k + 2]) ?? ([1, 0] as Point));
  const n = points.length;
  if (n < 5) return middle;
  const at = (k: number): Point => points[k % n];
  const carried = (t: Point | null, from: Point, to: Point): Point | null => {
    if (!t) return null;
    const chord = sub(to, from);
    const l = length(chord);
    if (!(l > 0)) return null;
    const c = scale(chord, 1 / l);
    const d = 2 * dot(t, c);
    return [c[0] * d - t[0], c[1] * d - t[1]];
  };
  return middle.map((m, k) => {
    if (!(closed || (k >= 2 && k + 2 < n))) return m;
    const p = at(k);
    const prev = at(k + n - 1);
    const next = at(k + 1);
    const left = carried(circleTangent(at(k + n - 2), prev, p), prev, p);
    const right = carried(circleTangent(p, next, at(k + 2)), next, p);
    if (left && right && angleBetween(left, right) < Math.min(angleBetween(m, left), angleBetween(m, right))) {
      const mean: Point = [left[0] + right[0], left[1] + right[1]];
      const l = length(mean);
      return l > 0 ? scale(mean, 1 / l) : m;
    }
    return m;
  });
}

/** The arc spline within `tolerance` of every point; `tangents` (unit, one per point) or estimated. */
export function fitArcs(points: Point[], tolerance: number, closed: boolean, tangents?: Point[]): Piece[] {
  // A number out of range is the core's bad_value, in its words; anything else is not a number.
  if (typeof tolerance !== "number") asPositive("tolerance", tolerance);
  if (!(tolerance > 0 && Number.isFinite(tolerance))) {
    throw fail("bad_value", { name: "tolerance", value: tolerance, expected: "a finite number > 0" });
  }
  const isClosed = asBool("closed", closed, true);
  asPoints(points, isClosed ? 3 : 2, isClosed);
  if (tangents !== undefined) {
    asPoints(tangents, points.length, false);
    if (tangents.length !== points.length) {
      throw new InputError(`tangents must have one per point (${points.length}), got ${tangents.length}`);
    }
  }
  closed = isClosed;
  const frame = frameAround(points);
  const local: Point[] = [];
  const given: Point[] = [];
  points.forEach((p, i) => {
    const q = toLocal(frame, p);
    const last = local[local.length - 1];
    if (!last || last[0] !== q[0] || last[1] !== q[1]) {
      local.push(q);
      if (tangents) given.push(tangents[i]);
    }
  });
  if (closed && local.length > 1 && local[0][0] === local[local.length - 1][0] && local[0][1] === local[local.length - 1][1]) {
    local.pop();
    given.length = Math.min(given.length, local.length);
  }
  if (local.length === 1) return [];
  if (local.length === 2) {
    const a = toWorld(frame, local[0]);
    const b = toWorld(frame, local[1]);
    const there: Piece = { kind: "line", start: a, end: b };
    return closed ? [there, { kind: "line", start: b, end: a }] : [there];
  }
  const unitTolerance = toLocal(frame, [tolerance, 0])[0] - toLocal(frame, [0, 0])[0];
  const fitter = new Fitter(local, tangents ? given : estimateTangents(local, closed), closed, unitTolerance);
  return fitter
    .run()
    .map((p) =>
      p.kind === "line"
        ? { kind: "line", start: toWorld(frame, p.start), end: toWorld(frame, p.end) }
        : { kind: "arc", start: toWorld(frame, p.start), end: toWorld(frame, p.end), centre: toWorld(frame, p.centre), sweep: p.sweep },
    );
}

/** The touch points of a corner cutter's polygon with its edges' corner circles, and the tangents there. */
export function touchPoints(points: Point[], closed: boolean, keepEnds: boolean): { at: Point[]; along: Point[] } {
  const isClosed = asBool("closed", closed, true);
  asBool("keepEnds", keepEnds, true);
  asPoints(points, isClosed ? 3 : 2, isClosed);
  const frame = frameAround(points);
  const local = points.map((p) => toLocal(frame, p));
  const ext = padded(local, closed, { before: 1, after: 1 }, "mirror");
  const pairs = new IncircleSpline(3).initial(ext, points.length, closed, keepEnds);
  return { at: pairs.map((q) => toWorld(frame, q.p)), along: pairs.map((q): Point => [-q.n[1], q.n[0]]) };
}

/** SVG path data of a spline: `L` for segments, `A` for arcs (SVG's sweep flag 1 is counter-clockwise here). */
export function pathData(pieces: Piece[], closed: boolean, fmt: (v: number) => string = String): string {
  if (!pieces.length) return "";
  const parts = [`M${fmt(pieces[0].start[0])},${fmt(pieces[0].start[1])}`];
  for (const p of pieces) {
    if (p.kind === "line") parts.push(`L${fmt(p.end[0])},${fmt(p.end[1])}`);
    else {
      const r = fmt(radius(p));
      parts.push(`A${r},${r} 0 ${Math.abs(p.sweep) > Math.PI ? 1 : 0} ${p.sweep > 0 ? 1 : 0} ${fmt(p.end[0])},${fmt(p.end[1])}`);
    }
  }
  return parts.join(" ") + (closed ? "Z" : "");
}
