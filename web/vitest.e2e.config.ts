import { defineConfig } from "vitest/config";

// The browser suite: the built page in Debian's chromium (see e2e/editor.test.ts).
export default defineConfig({ test: { include: ["e2e/**/*.test.ts"], testTimeout: 60_000, fileParallelism: false } });
