/* Embedding check: evaluate a cubic through the installed headers and library. */
#include <kerf/kerf.h>
#include <math.h>
#include <stdio.h>

int main(void)
{
    const double pts[] = { 0, 0, 1, 2, 3, 2, 4, 0 };
    kerf_bezier b;
    double p[2];
    b.degree = 3;
    b.dim = 2;
    b.points = pts;
    b.weights = NULL;
    if (kerf_bezier_eval(&b, 0.5, p, NULL) != KERF_OK) return 1;
    printf("kerf %s: B(0.5) = (%g, %g)\n", kerf_version(), p[0], p[1]);
    return (fabs(p[0] - 2.0) < 1e-15 && fabs(p[1] - 1.5) < 1e-15) ? 0 : 1;
}
