/* Calls the no_std kernel from C: a 0-step capturability query on one flat
 * foot (the friction/centre-of-pressure cone used in the Rust tests), slow
 * and fast. Exit code 0 when the answers are the expected ones. */
#include <math.h>
#include <stdio.h>

int croc_zero_step_f64(const double (*rows)[6], unsigned long count, const double c0[3],
                       const double dc0[3], double duration);
int croc_zero_step_f32(const float (*rows)[6], unsigned long count, const float c0[3],
                       const float dc0[3], float duration);
double croc_check_f64(const double c0[3], const double c1[3], double duration, const double y[3]);

int main(void) {
    const double mu = 0.5, hx = 0.2172 / 2, hy = 0.138 / 2;
    /* rows on (f, tau) of the total wrench about the origin, foot at the origin */
    const double rows[9][6] = {
        {0, 0, -1, 0, 0, 0},  {1, 0, -mu, 0, 0, 0}, {-1, 0, -mu, 0, 0, 0},
        {0, 1, -mu, 0, 0, 0}, {0, -1, -mu, 0, 0, 0}, {0, 0, -hx, 0, -1, 0},
        {0, 0, -hx, 0, 1, 0}, {0, 0, -hy, 1, 0, 0},  {0, 0, -hy, -1, 0, 0},
    };
    float rows32[9][6];
    for (int i = 0; i < 9; i++)
        for (int j = 0; j < 6; j++) rows32[i][j] = (float)rows[i][j];
    const double c0[3] = {0, 0, 0.8}, slow[3] = {0.1, 0, 0}, fast[3] = {3, 0, 0};
    const float c032[3] = {0, 0, 0.8f}, slow32[3] = {0.1f, 0, 0};
    int a = croc_zero_step_f64(rows, 9, c0, slow, 1.0);   /* 0 = Feasible */
    int b = croc_zero_step_f64(rows, 9, c0, fast, 1.0);   /* 1 = Infeasible */
    int c = croc_zero_step_f32(rows32, 9, c032, slow32, 1.0f);
    const double c1[3] = {0.2, 0, 0.8}, y[3] = {0.1, 0, 0.8};
    double sum = croc_check_f64(c0, c1, 1.2, y);
    printf("slow %d, fast %d, slow (f32) %d, checksum %.6f\n", a, b, c, sum);
    return (a == 0 && b == 1 && c == 0 && isfinite(sum)) ? 0 : 1;
}
