/** The core's tolerances, from the registry it writes (tools/make_vectors.py): one source. */
import { TOLERANCES } from "./registry.js";

export { TOLERANCES };
export const { TURN_SINE, ZERO_LENGTH, MAX_LEVELS, DEFAULT_MAX_POINTS, WEIGHT_SUM, HAIRPIN } = TOLERANCES;
