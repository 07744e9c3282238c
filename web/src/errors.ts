/** Bad input: the message names the problem and, where there is one, the index. */
export class InputError extends Error {
  constructor(message: string) {
    super(message);
    this.name = "InputError";
  }
}
