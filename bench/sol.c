/* The speed of light for one level of subdivision on this machine: read n points, write 2n (one
 * closed Chaikin level), with normal stores and with streaming (non-temporal) stores. circlecut's
 * kernels are judged against the faster of the two, measured in the same run (bench/run.py). */
#include <stddef.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

void sol_chaikin(const double *in, size_t n, double *out, int streaming) {
    for (size_t k = 0; k < n; k++) {
        size_t j = k + 1 == n ? 0 : k + 1;
        double ax = in[2 * k], ay = in[2 * k + 1], bx = in[2 * j], by = in[2 * j + 1];
        double x0 = 0.75 * ax + 0.25 * bx, y0 = 0.75 * ay + 0.25 * by;
        double x1 = 0.25 * ax + 0.75 * bx, y1 = 0.25 * ay + 0.75 * by;
#if defined(__SSE2__)
        if (streaming) {
            _mm_stream_pd(out + 4 * k, _mm_set_pd(y0, x0));
            _mm_stream_pd(out + 4 * k + 2, _mm_set_pd(y1, x1));
            continue;
        }
#endif
        out[4 * k] = x0;
        out[4 * k + 1] = y0;
        out[4 * k + 2] = x1;
        out[4 * k + 3] = y1;
    }
#if defined(__SSE2__)
    if (streaming) _mm_sfence();
#endif
}

/* `levels` closed Chaikin levels: each level read from one buffer and written to the other (the two
 * `scratch` buffers, each large enough for the level before last), the last one into `out` with the
 * same stores as sol_chaikin. The speed of light for a multi-level call that holds its levels. */
void sol_chaikin_levels(const double *in, size_t n, int levels, double *out, double *scratch_a, double *scratch_b,
                        int streaming) {
    const double *from = in;
    double *buffers[2] = {scratch_a, scratch_b};
    for (int level = 1; level < levels; level++) {
        double *to = buffers[level % 2];
        sol_chaikin(from, n, to, 0);
        from = to;
        n *= 2;
    }
    sol_chaikin(from, n, out, streaming);
}
