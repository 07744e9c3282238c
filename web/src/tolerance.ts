/** The core's tolerances, read from the registry it writes (tools/make_vectors.py): one source. */
import registry from "./registry.json" with { type: "json" };

export const TOLERANCES = registry.tolerances;
export const { TURN_SINE, ZERO_LENGTH, MAX_LEVELS, DEFAULT_MAX_POINTS, WEIGHT_SUM } = registry.tolerances;
