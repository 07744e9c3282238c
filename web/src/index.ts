/** circlecut for the browser and Node: every scheme of the core, held to the same golden vectors. */
export { type Point } from "./vec";
export { InputError } from "./errors";
export { TOLERANCES } from "./tolerance";
export { Scheme, schemes, type SchemeInfo, type Params } from "./scheme";
export { subdivide, levelSizes, type Options } from "./subdivide";
export { incircle, curvature, type Circle } from "./analysis";
