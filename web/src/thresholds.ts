/** The core's thresholds and limits, from the registry it writes (tools/make_vectors.py): one source. */
import { THRESHOLDS } from "./registry.js";

export { THRESHOLDS };
export const { TURN_SINE, ZERO_LENGTH, MAX_LEVELS, DEFAULT_MAX_POINTS, WEIGHT_SUM, HAIRPIN } = THRESHOLDS;
