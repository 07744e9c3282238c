// Times turf polygonSmooth on the polygons of a JSON file (a list of rings), median of repeats.
// Usage: node turf.mjs FILE ITERATIONS REPEATS  ->  prints {"seconds": s, "points": n}
import { readFileSync } from "node:fs";
import { featureCollection, polygon } from "@turf/helpers";
import polygonSmooth from "@turf/polygon-smooth";

const [file, iterations, repeats] = process.argv.slice(2);
const rings = JSON.parse(readFileSync(file, "utf8"));
const collection = featureCollection(rings.map((ring) => polygon([[...ring, ring[0]]])));
const times = [];
let points = 0;
for (let r = 0; r < Number(repeats); r++) {
  const start = process.hrtime.bigint();
  const out = polygonSmooth(collection, { iterations: Number(iterations) });
  times.push(Number(process.hrtime.bigint() - start) / 1e9);
  points = out.features.reduce((sum, f) => sum + f.geometry.coordinates[0].length - 1, 0);
}
times.sort((a, b) => a - b);
console.log(JSON.stringify({ seconds: times[Math.floor(times.length / 2)], points }));
