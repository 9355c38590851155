/* Dormand–Prince 8(5,3) explicit Runge–Kutta method with FSAL and 7th-order dense output.
 *
 * The method of Hairer's code DOP853: the 8th-order formula of P. J. Prince, J. R. Dormand,
 * "High order embedded Runge-Kutta formulae", J. Comput. Appl. Math. 7 (1981) 67–75, with
 * the error estimators of order 5 and 3 and the dense output of order 7 of E. Hairer,
 * S. P. Nørsett, G. Wanner, Solving Ordinary Differential Equations I, 2nd ed., Springer
 * 1993, §II.5 (the method) and §II.10 (the code, its error estimate
 * err = err5²/sqrt(err5² + 0.01·err3²)). Coefficients, error norm, the three extra stages
 * of the dense output and its polynomial (function CONTD8) transcribed from Hairer's
 * Fortran code dop853.f (subroutine DP86CO, http://www.unige.ch/~hairer/software.html), to
 * its 30 digits; SciPy's scipy/integrate/_ivp/dop853_coefficients.py lists the same numbers.
 *
 * Stage numbering: k[i−1] is Hairer's stage i (1..12), k[12] = f(t + h, ynew) (FSAL,
 * Hairer's "stage 13", evaluated only for an accepted step, like DOP853), k[13..15] the
 * dense output's stages 14..16 (Hairer reuses K10, K2, K3 for them; here they have their
 * own vectors, so that the step's stages stay intact and the dense output can be formed
 * lazily after the FSAL swap, src/solver/evolve.c). 12 rhs evaluations per accepted step
 * (11 per rejected one), 3 more for a step whose dense output is used.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "solver/ode_impl.h"

#include <math.h>

/* Nodes c_i (c12 = c13 = 1). */
#define C2 0.526001519587677318785587544488e-01
#define C3 0.789002279381515978178381316732e-01
#define C4 0.118350341907227396726757197510e+00
#define C5 0.281649658092772603273242802490e+00
#define C6 0.333333333333333333333333333333e+00
#define C7 0.25e+00
#define C8 0.307692307692307692307692307692e+00
#define C9 0.651282051282051282051282051282e+00
#define C10 0.6e+00
#define C11 0.857142857142857142857142857142e+00
#define C14 0.1e+00
#define C15 0.2e+00
#define C16 0.777777777777777777777777777778e+00

/* 8th-order weights b_i (b2..b5 = 0). */
#define B1 5.42937341165687622380535766363e-2
#define B6 4.45031289275240888144113950566e0
#define B7 1.89151789931450038304281599044e0
#define B8 -5.8012039600105847814672114227e0
#define B9 3.1116436695781989440891606237e-1
#define B10 -1.52160949662516078556178806805e-1
#define B11 2.01365400804030348374776537501e-1
#define B12 4.47106157277725905176885569043e-2

/* 3rd-order embedded weights: e3 = Σ b_i k_i − (BHH1 k1 + BHH2 k9 + BHH3 k12). */
#define BHH1 0.244094488188976377952755905512e+00
#define BHH2 0.733846688281611857341361741547e+00
#define BHH3 0.220588235294117647058823529412e-01

/* 5th-order error coefficients (DOP853 ER1..ER12). */
#define ER1 0.1312004499419488073250102996e-01
#define ER6 -0.1225156446376204440720569753e+01
#define ER7 -0.4957589496572501915214079952e+00
#define ER8 0.1664377182454986536961530415e+01
#define ER9 -0.3503288487499736816886487290e+00
#define ER10 0.3341791187130174790297318841e+00
#define ER11 0.8192320648511571246570742613e-01
#define ER12 -0.2235530786388629525884427845e-01

/* Coupling coefficients a_ij of the 12 stages. */
#define A21 5.26001519587677318785587544488e-2
#define A31 1.97250569845378994544595329183e-2
#define A32 5.91751709536136983633785987549e-2
#define A41 2.95875854768068491816892993775e-2
#define A43 8.87627564304205475450678981324e-2
#define A51 2.41365134159266685502369798665e-1
#define A53 -8.84549479328286085344864962717e-1
#define A54 9.24834003261792003115737966543e-1
#define A61 3.7037037037037037037037037037e-2
#define A64 1.70828608729473871279604482173e-1
#define A65 1.25467687566822425016691814123e-1
#define A71 3.7109375e-2
#define A74 1.70252211019544039314978060272e-1
#define A75 6.02165389804559606850219397283e-2
#define A76 -1.7578125e-2
#define A81 3.70920001185047927108779319836e-2
#define A84 1.70383925712239993810214054705e-1
#define A85 1.07262030446373284651809199168e-1
#define A86 -1.53194377486244017527936158236e-2
#define A87 8.27378916381402288758473766002e-3
#define A91 6.24110958716075717114429577812e-1
#define A94 -3.36089262944694129406857109825e0
#define A95 -8.68219346841726006818189891453e-1
#define A96 2.75920996994467083049415600797e1
#define A97 2.01540675504778934086186788979e1
#define A98 -4.34898841810699588477366255144e1
#define A101 4.77662536438264365890433908527e-1
#define A104 -2.48811461997166764192642586468e0
#define A105 -5.90290826836842996371446475743e-1
#define A106 2.12300514481811942347288949897e1
#define A107 1.52792336328824235832596922938e1
#define A108 -3.32882109689848629194453265587e1
#define A109 -2.03312017085086261358222928593e-2
#define A111 -9.3714243008598732571704021658e-1
#define A114 5.18637242884406370830023853209e0
#define A115 1.09143734899672957818500254654e0
#define A116 -8.14978701074692612513997267357e0
#define A117 -1.85200656599969598641566180701e1
#define A118 2.27394870993505042818970056734e1
#define A119 2.49360555267965238987089396762e0
#define A1110 -3.0467644718982195003823669022e0
#define A121 2.27331014751653820792359768449e0
#define A124 -1.05344954667372501984066689879e1
#define A125 -2.00087205822486249909675718444e0
#define A126 -1.79589318631187989172765950534e1
#define A127 2.79488845294199600508499808837e1
#define A128 -2.85899827713502369474065508674e0
#define A129 -8.87285693353062954433549289258e0
#define A1210 1.23605671757943030647266201528e1
#define A1211 6.43392746015763530355970484046e-1

/* Coupling coefficients of the dense output's stages 14..16 (13 = the FSAL stage). */
#define A141 5.61675022830479523392909219681e-2
#define A147 2.53500210216624811088794765333e-1
#define A148 -2.46239037470802489917441475441e-1
#define A149 -1.24191423263816360469010140626e-1
#define A1410 1.5329179827876569731206322685e-1
#define A1411 8.20105229563468988491666602057e-3
#define A1412 7.56789766054569976138603589584e-3
#define A1413 -8.298e-3
#define A151 3.18346481635021405060768473261e-2
#define A156 2.83009096723667755288322961402e-2
#define A157 5.35419883074385676223797384372e-2
#define A158 -5.49237485713909884646569340306e-2
#define A1511 -1.08347328697249322858509316994e-4
#define A1512 3.82571090835658412954920192323e-4
#define A1513 -3.40465008687404560802977114492e-4
#define A1514 1.41312443674632500278074618366e-1
#define A161 -4.28896301583791923408573538692e-1
#define A166 -4.69762141536116384314449447206e0
#define A167 7.68342119606259904184240953878e0
#define A168 4.06898981839711007970213554331e0
#define A169 3.56727187455281109270669543021e-1
#define A1613 -1.39902416515901462129418009734e-3
#define A1614 2.9475147891527723389556272149e0
#define A1615 -9.15095847217987001081870187138e0

/* Dense output coefficients d_ij of the 5th..8th coefficient vectors (CONT(.., 4..7)). */
#define D41 -0.84289382761090128651353491142e+01
#define D46 0.56671495351937776962531783590e+00
#define D47 -0.30689499459498916912797304727e+01
#define D48 0.23846676565120698287728149680e+01
#define D49 0.21170345824450282767155149946e+01
#define D410 -0.87139158377797299206789907490e+00
#define D411 0.22404374302607882758541771650e+01
#define D412 0.63157877876946881815570249290e+00
#define D413 -0.88990336451333310820698117400e-01
#define D414 0.18148505520854727256656404962e+02
#define D415 -0.91946323924783554000451984436e+01
#define D416 -0.44360363875948939664310572000e+01
#define D51 0.10427508642579134603413151009e+02
#define D56 0.24228349177525818288430175319e+03
#define D57 0.16520045171727028198505394887e+03
#define D58 -0.37454675472269020279518312152e+03
#define D59 -0.22113666853125306036270938578e+02
#define D510 0.77334326684722638389603898808e+01
#define D511 -0.30674084731089398182061213626e+02
#define D512 -0.93321305264302278729567221706e+01
#define D513 0.15697238121770843886131091075e+02
#define D514 -0.31139403219565177677282850411e+02
#define D515 -0.93529243588444783865713862664e+01
#define D516 0.35816841486394083752465898540e+02
#define D61 0.19985053242002433820987653617e+02
#define D66 -0.38703730874935176555105901742e+03
#define D67 -0.18917813819516756882830838328e+03
#define D68 0.52780815920542364900561016686e+03
#define D69 -0.11573902539959630126141871134e+02
#define D610 0.68812326946963000169666922661e+01
#define D611 -0.10006050966910838403183860980e+01
#define D612 0.77771377980534432092869265740e+00
#define D613 -0.27782057523535084065932004339e+01
#define D614 -0.60196695231264120758267380846e+02
#define D615 0.84320405506677161018159903784e+02
#define D616 0.11992291136182789328035130030e+02
#define D71 -0.25693933462703749003312586129e+02
#define D76 -0.15418974869023643374053993627e+03
#define D77 -0.23152937917604549567536039109e+03
#define D78 0.35763911791061412378285349910e+03
#define D79 0.93405324183624310003907691704e+02
#define D710 -0.37458323136451633156875139351e+02
#define D711 0.10409964950896230045147246184e+03
#define D712 0.29840293426660503123344363579e+02
#define D713 -0.43533456590011143754432175058e+02
#define D714 0.96324553959188282948394950600e+02
#define D715 -0.39177261675615439165231486172e+02
#define D716 -0.14972683625798562581422125276e+03

/** Weight of the 3rd-order estimate in the error denominator (dop853.f:
 *  DENO = ERR + 0.01·ERR2). */
#define DOP853_ERR3_WEIGHT 0.01

/* Step-size control: DOP853's defaults (control.c has the law). */
/** PI exponent of the previous error: DOP853 default BETA = 0 (a plain I controller). */
#define DOP853_BETA 0.0
/** Weight of beta in alpha = 1/8 − 0.2·beta (DOP853 EXPO1 = 1/8 − BETA·0.2). */
#define DOP853_BETA_WEIGHT 0.2
/** Safety factor on the optimal step (DOP853 SAFE = 0.9). */
#define DOP853_SAFETY 0.9
/** Smallest step ratio (DOP853 FAC1 = 0.333). */
#define DOP853_FACMIN 0.333
/** Largest step ratio (DOP853 FAC2 = 6). */
#define DOP853_FACMAX 6.0

enum { DOP853_STAGES = 13, DOP853_DENSE_STAGES = 3, DOP853_DENSE = 8 };
/** System size with its own unrolled copy of the step (the 4-state lumped gear model),
 *  as in dopri5.c; other sizes use the loop. */
#define GD_DOP853_FIXED_DIM ((size_t)4)

/* One counted rhs evaluation (a failed one counts too, as in dopri5.c). */

/* The step for dimension n; always inlined, once with the literal GD_DOP853_FIXED_DIM and
 * once with the run-time dim (same arithmetic element by element, see dopri5.c). */
static inline __attribute__((always_inline)) int
dop853_step_n(const gd_ode_system *sys, size_t n, double t, double h, const double *y,
              double *const *k, double *ynew, double *ytmp, double rtol, double atol,
              double *err, unsigned long *nfev) {
  /* distinct workspace blocks (restrict: stage loops kept in registers / vectorised) */
  const double *restrict k1 = k[0];
  double *restrict k2 = k[1], *restrict k3 = k[2], *restrict k4 = k[3], *restrict k5 = k[4],
                   *restrict k6 = k[5], *restrict k7 = k[6], *restrict k8 = k[7],
                   *restrict k9 = k[8], *restrict k10 = k[9], *restrict k11 = k[10],
                   *restrict k12 = k[11], *restrict k13 = k[12];
  const double *restrict y0 = y;
  double *restrict yt = ytmp;
  double *restrict yn = ynew;
  int rc;

  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * A21 * k1[i];
  }
  if ((rc = gd_ode_eval(sys, t + C2 * h, yt, k2, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A31 * k1[i] + A32 * k2[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C3 * h, yt, k3, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A41 * k1[i] + A43 * k3[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C4 * h, yt, k4, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A51 * k1[i] + A53 * k3[i] + A54 * k4[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C5 * h, yt, k5, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A61 * k1[i] + A64 * k4[i] + A65 * k5[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C6 * h, yt, k6, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A71 * k1[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C7 * h, yt, k7, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A81 * k1[i] + A84 * k4[i] + A85 * k5[i] + A86 * k6[i] + A87 * k7[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C8 * h, yt, k8, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A91 * k1[i] + A94 * k4[i] + A95 * k5[i] + A96 * k6[i] + A97 * k7[i] +
                         A98 * k8[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C9 * h, yt, k9, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A101 * k1[i] + A104 * k4[i] + A105 * k5[i] + A106 * k6[i] +
                         A107 * k7[i] + A108 * k8[i] + A109 * k9[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C10 * h, yt, k10, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A111 * k1[i] + A114 * k4[i] + A115 * k5[i] + A116 * k6[i] +
                         A117 * k7[i] + A118 * k8[i] + A119 * k9[i] + A1110 * k10[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C11 * h, yt, k11, nfev)) != 0) {
    return rc;
  }
  const double tph = t + h;
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A121 * k1[i] + A124 * k4[i] + A125 * k5[i] + A126 * k6[i] +
                         A127 * k7[i] + A128 * k8[i] + A129 * k9[i] + A1210 * k10[i] +
                         A1211 * k11[i]);
  }
  if ((rc = gd_ode_eval(sys, tph, yt, k12, nfev)) != 0) {
    return rc;
  }

  /* New state and the two error sums (dop853.f: ERR from the 5th-order, ERR2 from the
   * 3rd-order difference, both without the factor h); `finite` stays 0 unless ynew has an
   * Inf/NaN (0·Inf = NaN), which then propagates into err. */
  double sum5 = 0.0, sum3 = 0.0, finite = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double bk = B1 * k1[i] + B6 * k6[i] + B7 * k7[i] + B8 * k8[i] + B9 * k9[i] +
                      B10 * k10[i] + B11 * k11[i] + B12 * k12[i];
    yn[i] = y0[i] + h * bk;
    const double ay = fabs(y0[i]), an = fabs(yn[i]);
    const double sk = atol + rtol * (ay > an ? ay : an);
    const double q3 = (bk - BHH1 * k1[i] - BHH2 * k9[i] - BHH3 * k12[i]) / sk;
    const double q5 = (ER1 * k1[i] + ER6 * k6[i] + ER7 * k7[i] + ER8 * k8[i] + ER9 * k9[i] +
                       ER10 * k10[i] + ER11 * k11[i] + ER12 * k12[i]) /
                      sk;
    sum3 += q3 * q3;
    sum5 += q5 * q5;
    finite += 0.0 * yn[i];
  }
  /* err = h·‖e5‖²/sqrt(‖e5‖² + 0.01‖e3‖²) (RMS norms): O(h^8), the 3rd-order term keeping
   * it from being too optimistic for large h (Hairer I, §II.10) */
  double deno = sum5 + DOP853_ERR3_WEIGHT * sum3;
  if (deno <= 0.0) {
    deno = 1.0; /* dop853.f: both sums zero (a polynomial solution) gives err = 0 */
  }
  double e = h * sum5 * sqrt(1.0 / ((double)n * deno)) + finite;

  /* FSAL stage only for an accepted step (dop853.f evaluates it after the acceptance test);
   * a non-finite derivative there rejects the step like a non-finite state */
  if (e <= 1.0) {
    if ((rc = gd_ode_eval(sys, tph, yn, k13, nfev)) != 0) {
      return rc;
    }
    double fin13 = 0.0;
    for (size_t i = 0; i < n; ++i) {
      fin13 += 0.0 * k13[i];
    }
    e += fin13;
  }
  *err = e;
  return 0;
}

static int
dop853_step(const gd_ode_system *sys, double t, double h, const double *y, double *const *k,
            double *ynew, double *ytmp, double rtol, double atol, double *err,
            unsigned long *nfev) {
  if (sys->dim == GD_DOP853_FIXED_DIM) {
    return dop853_step_n(sys, GD_DOP853_FIXED_DIM, t, h, y, k, ynew, ytmp, rtol, atol, err,
                         nfev);
  }
  return dop853_step_n(sys, sys->dim, t, h, y, k, ynew, ytmp, rtol, atol, err, nfev);
}

/* The three extra stages (14..16 at c = 0.1, 0.2, 7/9) and the 8 coefficient vectors of
 * the interpolant (dop853.f, loops 62, 51–53, 63). y = start, ynew = end of the step. */
static inline __attribute__((always_inline)) int
dop853_dense_prepare_n(const gd_ode_system *sys, size_t n, double t, double h,
                       const double *y, const double *ynew, double *const *k, double *ytmp,
                       double *cont, unsigned long *nfev) {
  const double *restrict k1 = k[0], *restrict k6 = k[5], *restrict k7 = k[6],
                         *restrict k8 = k[7], *restrict k9 = k[8], *restrict k10 = k[9],
                         *restrict k11 = k[10], *restrict k12 = k[11], *restrict k13 = k[12];
  double *restrict k14 = k[13], *restrict k15 = k[14], *restrict k16 = k[15];
  const double *restrict y0 = y;
  double *restrict yt = ytmp;
  int rc;

  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A141 * k1[i] + A147 * k7[i] + A148 * k8[i] + A149 * k9[i] +
                         A1410 * k10[i] + A1411 * k11[i] + A1412 * k12[i] + A1413 * k13[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C14 * h, yt, k14, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A151 * k1[i] + A156 * k6[i] + A157 * k7[i] + A158 * k8[i] +
                         A1511 * k11[i] + A1512 * k12[i] + A1513 * k13[i] + A1514 * k14[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C15 * h, yt, k15, nfev)) != 0) {
    return rc;
  }
  for (size_t i = 0; i < n; ++i) {
    yt[i] = y0[i] + h * (A161 * k1[i] + A166 * k6[i] + A167 * k7[i] + A168 * k8[i] +
                         A169 * k9[i] + A1613 * k13[i] + A1614 * k14[i] + A1615 * k15[i]);
  }
  if ((rc = gd_ode_eval(sys, t + C16 * h, yt, k16, nfev)) != 0) {
    return rc;
  }

  double *restrict r1 = cont, *restrict r2 = cont + n, *restrict r3 = cont + 2 * n,
                   *restrict r4 = cont + 3 * n, *restrict r5 = cont + 4 * n,
                   *restrict r6 = cont + 5 * n, *restrict r7 = cont + 6 * n,
                   *restrict r8 = cont + 7 * n;
  for (size_t i = 0; i < n; ++i) {
    const double ydiff = ynew[i] - y0[i];
    const double bspl = h * k1[i] - ydiff;
    r1[i] = y0[i];
    r2[i] = ydiff;
    r3[i] = bspl;
    r4[i] = ydiff - h * k13[i] - bspl;
    r5[i] = h * (D41 * k1[i] + D46 * k6[i] + D47 * k7[i] + D48 * k8[i] + D49 * k9[i] +
                 D410 * k10[i] + D411 * k11[i] + D412 * k12[i] + D413 * k13[i] +
                 D414 * k14[i] + D415 * k15[i] + D416 * k16[i]);
    r6[i] = h * (D51 * k1[i] + D56 * k6[i] + D57 * k7[i] + D58 * k8[i] + D59 * k9[i] +
                 D510 * k10[i] + D511 * k11[i] + D512 * k12[i] + D513 * k13[i] +
                 D514 * k14[i] + D515 * k15[i] + D516 * k16[i]);
    r7[i] = h * (D61 * k1[i] + D66 * k6[i] + D67 * k7[i] + D68 * k8[i] + D69 * k9[i] +
                 D610 * k10[i] + D611 * k11[i] + D612 * k12[i] + D613 * k13[i] +
                 D614 * k14[i] + D615 * k15[i] + D616 * k16[i]);
    r8[i] = h * (D71 * k1[i] + D76 * k6[i] + D77 * k7[i] + D78 * k8[i] + D79 * k9[i] +
                 D710 * k10[i] + D711 * k11[i] + D712 * k12[i] + D713 * k13[i] +
                 D714 * k14[i] + D715 * k15[i] + D716 * k16[i]);
  }
  return 0;
}

static int dop853_dense_prepare(const gd_ode_system *sys, double t, double h, const double *y,
                                const double *ynew, double *const *k, double *ytmp,
                                double *cont, unsigned long *nfev) {
  if (sys->dim == GD_DOP853_FIXED_DIM) {
    return dop853_dense_prepare_n(sys, GD_DOP853_FIXED_DIM, t, h, y, ynew, k, ytmp, cont,
                                  nfev);
  }
  return dop853_dense_prepare_n(sys, sys->dim, t, h, y, ynew, k, ytmp, cont, nfev);
}

/* CONTD8: y(t_old + θh) = r1 + θ(r2 + (1−θ)(r3 + θ(r4 + (1−θ)·p))),
 * p = r5 + θ(r6 + (1−θ)(r7 + θ r8)). */
static void dop853_dense_eval(size_t n, const double *cont, double theta, double *yout) {
  const double theta1 = 1.0 - theta;
  const double *r1 = cont, *r2 = cont + n, *r3 = cont + 2 * n, *r4 = cont + 3 * n,
               *r5 = cont + 4 * n, *r6 = cont + 5 * n, *r7 = cont + 6 * n, *r8 = cont + 7 * n;
  for (size_t i = 0; i < n; ++i) {
    const double conpar = r5[i] + theta * (r6[i] + theta1 * (r7[i] + theta * r8[i]));
    yout[i] = r1[i] + theta * (r2[i] + theta1 * (r3[i] + theta * (r4[i] + theta1 * conpar)));
  }
}

const gd_ode_stepper_type gd_ode_stepper_dop853 = {
    .name = "dop853",
    .order = 8,
    .error_order = 7, /* err = O(h^8): alpha = 1/8 (dop853.f EXPO1 with BETA = 0) */
    .stages = DOP853_STAGES,
    .dense_stages = DOP853_DENSE_STAGES,
    .n_dense = DOP853_DENSE,
    .control = {.beta = DOP853_BETA,
                .beta_weight = DOP853_BETA_WEIGHT,
                .safety = DOP853_SAFETY,
                .facmin = DOP853_FACMIN,
                .facmax = DOP853_FACMAX},
    .step = dop853_step,
    .dense_prepare = dop853_dense_prepare,
    .dense_eval = dop853_dense_eval,
};
