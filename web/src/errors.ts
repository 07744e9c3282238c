/** Bad input: the message names the problem and, where there is one, the index. Messages are the
 * core's own (registry.ts), so every language reports a problem in the same words. */
import { type ErrorKind, MESSAGES } from "./registry.js";

export class InputError extends Error {
  /** The core's name for this kind of error, where it is one of the core's. */
  readonly kind: ErrorKind | "input";
  readonly index: number | null;

  constructor(message: string, kind: ErrorKind | "input" = "input", index: number | null = null) {
    super(message);
    this.name = "InputError";
    this.kind = kind;
    this.index = index;
  }
}

/** The core's message of `kind`, each `{field}` replaced by the field's text. */
export function message(kind: ErrorKind, fields: Readonly<Record<string, unknown>>): string {
  return MESSAGES[kind].replace(/\{(\w+)\}/g, (whole, key: string) => (key in fields ? String(fields[key]) : whole));
}

/** The core's error of `kind`; `index` is the point at fault, where there is one. */
export function fail(kind: ErrorKind, fields: Readonly<Record<string, unknown>>): InputError {
  const index = typeof fields.index === "number" ? fields.index : null;
  return new InputError(message(kind, fields), kind, index);
}
