import { defineConfig, type Plugin } from "vite";

/**
 * The built page as one self-contained index.html: its script and stylesheet inlined. Chromium
 * refuses module scripts and stylesheets from `file://` URLs, so a page that loads them from
 * assets/ is blank when opened from disk; inlined, it works from disk, any static server and the
 * gallery's link alike.
 */
function selfContained(): Plugin {
  return {
    name: "circlecut-self-contained",
    enforce: "post",
    generateBundle(_options, bundle) {
      const html = Object.values(bundle).find((item) => item.type === "asset" && item.fileName === "index.html");
      if (html?.type !== "asset") return;
      let text = String(html.source);
      for (const [name, item] of Object.entries(bundle)) {
        const reference = new RegExp(`<script[^>]*src="\\./${name.replace(/[.]/g, "\\.")}"[^>]*></script>`);
        if (item.type === "chunk" && reference.test(text)) {
          // A script's text may not hold "</script" inside an inline <script>.
          const code = item.code.replace(/<\/script/gi, "<\\/script");
          text = text.replace(reference, () => `<script type="module">${code}</script>`);
          delete bundle[name];
        }
        const link = new RegExp(`<link[^>]*href="\\./${name.replace(/[.]/g, "\\.")}"[^>]*>`);
        if (item.type === "asset" && name.endsWith(".css") && link.test(text)) {
          const css = String(item.source).replace(/<\/style/gi, "<\\/style");
          text = text.replace(link, () => `<style>${css}</style>`);
          delete bundle[name];
        }
      }
      html.source = text;
    },
  };
}

// A relative base and everything inlined: the built page opens from any folder or server.
export default defineConfig({
  base: "./",
  plugins: [selfContained()],
  build: { outDir: "dist", emptyOutDir: true, assetsInlineLimit: Number.POSITIVE_INFINITY, modulePreload: false },
  server: { host: "127.0.0.1" },
  preview: { host: "127.0.0.1" },
});
