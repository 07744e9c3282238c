/** circlecut for the browser and Node: every scheme of the core, held to the same golden vectors. */
export { type Point } from "./vec.js";
export { InputError } from "./errors.js";
export { TOLERANCES } from "./tolerance.js";
export { VERSION, type ParamInfo, type ParamRange, type Preserves } from "./registry.js";
export { Scheme, inRange, schemes, type SchemeInfo, type Params } from "./scheme.js";
export { subdivide, subdivideLevels, levelSizes, type Options } from "./subdivide.js";
export { incircle, curvature, type Circle } from "./analysis.js";
