/** A nonlinear rule: a quantity per vertex from its three-point neighbourhood, computed once and
 * shared by both edges, then the new points of each edge from its two ends and their quantities. */
import type { Point } from "./vec.js";

export interface LocalRule<V> {
  readonly vertexSlots: number;
  readonly edgeSlots: number;
  vertex(prev: Point, p: Point, next: Point): V;
  /** The quantity of a vertex known to be straight (the kept ends' stubs of a rule that cuts on the edges). */
  flat?(prev: Point, p: Point, next: Point): V;
  vertexPoints(p: Point, vp: V, out: Point[]): void;
  edgePoints(p: Point, q: Point, vp: V, vq: V, out: Point[]): void;
}
