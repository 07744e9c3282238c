/** `lian3b`: Lian–Wang–Yang's binary corner cutting (23): the points of `lian3` without the vertices. */

import type { Params } from "./index.js";
import { Lian3 } from "./lian3.js";

export const rule = (p: Params): Lian3 => new Lian3(p.w, false);
