/* The C API (fulcrum/fulcrum.h) from C99: every function, its failure paths
 * (NULL handles, bad paths, out-of-range indices, non-finite inputs, a data
 * handle of another model, a diverging scenario), and numbers that can be
 * checked by hand or by identities of the dynamics:
 *   - rnea(q, v, aba(q, v, tau)) == tau, M qdd + rnea(q, v, 0) == tau, M
 *     symmetric (the paper's pendulum, and the shared G1 when present);
 *   - mass, centre of mass, its velocity and the centroidal momentum of the
 *     pendulum against the formulas of its boxes (robots/models/paper_pendulum.urdf);
 *   - the simulator: determinism, the flat state round trip, the sensors
 *     against the state, the step split against whole steps, and an external
 *     PD controller written here that holds the pendulum up where the
 *     scenario alone lets it fall.
 * Returns non-zero when any check fails. */
#include <fulcrum/fulcrum.h>

#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef FULCRUM_SOURCE_DIR
#error "FULCRUM_SOURCE_DIR must be defined"
#endif
#ifndef FULCRUM_SHARED_ROBOTS
#error "FULCRUM_SHARED_ROBOTS must be defined"
#endif
#ifndef FULCRUM_C_TEST_DATA
#error "FULCRUM_C_TEST_DATA must be defined"
#endif

static int g_checks = 0, g_failures = 0;

#define CHECK(cond)                                                                                   \
  do {                                                                                                \
    ++g_checks;                                                                                       \
    if (!(cond)) {                                                                                    \
      ++g_failures;                                                                                   \
      fprintf(stderr, "%s:%d: CHECK(%s) failed (last error: %s)\n", __FILE__, __LINE__, #cond,          \
              fulcrum_last_error());                                                                  \
    }                                                                                                 \
  } while (0)

#define CHECK_NEAR(a, b, tol)                                                                         \
  do {                                                                                                \
    const double a_ = (a), b_ = (b);                                                                  \
    ++g_checks;                                                                                       \
    if (!(fabs(a_ - b_) <= (tol))) {                                                                  \
      ++g_failures;                                                                                   \
      fprintf(stderr, "%s:%d: |%s - %s| = |%.17g - %.17g| = %.3g > %.3g\n", __FILE__, __LINE__, #a, #b, \
              a_, b_, fabs(a_ - b_), (double)(tol));                                                  \
    }                                                                                                 \
  } while (0)

/* The last error contains `part`. */
#define CHECK_ERROR_HAS(part) CHECK(strstr(fulcrum_last_error(), (part)) != NULL)

static const char* const kPendulum = FULCRUM_SOURCE_DIR "/robots/models/paper_pendulum.urdf";
static const char* const kFreeFall = FULCRUM_SOURCE_DIR "/scenarios/pendulum_free_fall_2dof.yaml";
static const char* const kHold = FULCRUM_C_TEST_DATA "/pendulum_hold.yaml";
static const char* const kDiverge = FULCRUM_C_TEST_DATA "/diverge.yaml";
static const char* const kBadKey = FULCRUM_C_TEST_DATA "/bad_key.yaml";
static const char* const kSlab = FULCRUM_SOURCE_DIR "/tests/data/bindings/slab_incline.yaml";
static const double kPi = 3.14159265358979323846;

/* Deterministic pseudo-random numbers in [-1, 1] (xorshift64). */
static unsigned long long g_rng = 0x2545F4914F6CDD1DULL;
static double uniform(void) {
  g_rng ^= g_rng << 13;
  g_rng ^= g_rng >> 7;
  g_rng ^= g_rng << 17;
  return (double)(g_rng >> 11) / 4503599627370496.0 - 1.0; /* 2^52 */
}

static int fileExists(const char* path) {
  FILE* f = fopen(path, "r");
  if (!f) return 0;
  fclose(f);
  return 1;
}

/* A random state of model m: unit quaternion for a floating base. */
static void randomState(const fulcrum_model* m, double* q, double* v, double* tau) {
  const int nq = fulcrum_model_nq(m), nv = fulcrum_model_nv(m);
  int k;
  for (k = 0; k < nq; ++k) q[k] = uniform();
  if (fulcrum_model_floating(m) == 1) {
    double n = 0.0;
    for (k = 3; k < 7; ++k) n += q[k] * q[k];
    n = sqrt(n);
    for (k = 3; k < 7; ++k) q[k] /= n;
  }
  for (k = 0; k < nv; ++k) {
    v[k] = uniform();
    tau[k] = uniform();
  }
}

static double maxAbs(const double* x, int n) {
  double m = 0.0;
  int k;
  for (k = 0; k < n; ++k)
    if (fabs(x[k]) > m) m = fabs(x[k]);
  return m;
}

/* ---- library --------------------------------------------------------------- */

static void testVersionAndErrors(void) {
  CHECK(strcmp(fulcrum_version(), FULCRUM_EXPECTED_VERSION) == 0);
  CHECK(strcmp(fulcrum_version(), "0.2.0") == 0);
  CHECK(fulcrum_last_error() != NULL);
  CHECK(strcmp(fulcrum_last_error(), "") == 0); /* nothing failed yet */
}

/* ---- models ---------------------------------------------------------------- */

static void testModelLoading(void) {
  char err[512];
  char small[8];
  fulcrum_model* m;
  double g[3];

  /* Bad paths: NULL with the message in the buffer and in last_error. */
  strcpy(err, "untouched");
  CHECK(fulcrum_model_load_urdf(NULL, 0, err, sizeof err) == NULL);
  CHECK(strstr(err, "path is NULL") != NULL);
  CHECK(strcmp(err, fulcrum_last_error()) == 0);
  CHECK(fulcrum_model_load_urdf("/no/such/robot.urdf", 1, err, sizeof err) == NULL);
  CHECK(strstr(err, "/no/such/robot.urdf") != NULL);
  CHECK_ERROR_HAS("/no/such/robot.urdf");
  /* A buffer too small: truncated, terminated. */
  CHECK(fulcrum_model_load_urdf("/no/such/robot.urdf", 0, small, sizeof small) == NULL);
  CHECK(strlen(small) == sizeof small - 1);
  CHECK(strncmp(small, fulcrum_last_error(), sizeof small - 1) == 0);
  /* No buffer at all is allowed. */
  CHECK(fulcrum_model_load_urdf("/no/such/robot.urdf", 0, NULL, 0) == NULL);
  /* Not a URDF: the scenario file. */
  CHECK(fulcrum_model_load_urdf(kFreeFall, 0, err, sizeof err) == NULL);
  CHECK(strlen(err) > 0);

  /* Fixed base: the hip only (the foot and the lower link are welded to the world). */
  m = fulcrum_model_load_urdf(kPendulum, 0, err, sizeof err);
  CHECK(m != NULL);
  if (!m) return;
  CHECK(err[0] == '\0');
  CHECK(fulcrum_model_nq(m) == 1);
  CHECK(fulcrum_model_nv(m) == 1);
  CHECK(fulcrum_model_nbodies(m) == 1);
  CHECK(fulcrum_model_floating(m) == 0);
  CHECK(fulcrum_model_njoints(m) == 1);
  CHECK(fulcrum_model_joint_name(m, 0) != NULL && strcmp(fulcrum_model_joint_name(m, 0), "hip") == 0);
  CHECK(fulcrum_model_joint_qindex(m, 0) == 0);
  CHECK(fulcrum_model_joint_vindex(m, 0) == 0);
  CHECK(fulcrum_model_joint_index(m, "hip") == 0);
  CHECK(fulcrum_model_joint_index(m, "knee") == -1);
  CHECK_ERROR_HAS("knee");
  CHECK(fulcrum_model_joint_index(m, NULL) == -1);
  CHECK_NEAR(fulcrum_model_mass(m), 13.5, 1e-12);
  CHECK(fulcrum_model_gravity(m, g) == 0);
  CHECK(g[0] == 0.0 && g[1] == 0.0 && g[2] == -9.81);
  CHECK(fulcrum_model_gravity(m, NULL) != 0);
  /* Out-of-range joints. */
  CHECK(fulcrum_model_joint_name(m, 1) == NULL);
  CHECK_ERROR_HAS("out of range");
  CHECK(fulcrum_model_joint_name(m, -1) == NULL);
  CHECK(fulcrum_model_joint_qindex(m, 1) == -1);
  CHECK(fulcrum_model_joint_vindex(m, -3) == -1);
  fulcrum_model_free(m);

  /* Floating base: [p, quat, hip], [w, v, hip]. */
  m = fulcrum_model_load_urdf(kPendulum, 1, NULL, 0);
  CHECK(m != NULL);
  if (!m) return;
  {
    double q[8];
    int k;
    CHECK(fulcrum_model_nq(m) == 8);
    CHECK(fulcrum_model_nv(m) == 7);
    CHECK(fulcrum_model_nbodies(m) == 2);
    CHECK(fulcrum_model_floating(m) == 1);
    CHECK(fulcrum_model_njoints(m) == 1);
    CHECK(fulcrum_model_joint_qindex(m, 0) == 7);
    CHECK(fulcrum_model_joint_vindex(m, 0) == 6);
    CHECK_NEAR(fulcrum_model_mass(m), 13.5, 1e-12);
    for (k = 0; k < 8; ++k) q[k] = 42.0;
    CHECK(fulcrum_model_neutral(m, q) == 0);
    CHECK(q[0] == 0.0 && q[1] == 0.0 && q[2] == 0.0 && q[3] == 1.0 && q[4] == 0.0 && q[5] == 0.0 && q[6] == 0.0 &&
          q[7] == 0.0);
    CHECK(fulcrum_model_neutral(m, NULL) != 0);
  }
  fulcrum_model_free(m);

  /* NULL handles. */
  CHECK(fulcrum_model_nq(NULL) == -1);
  CHECK_ERROR_HAS("NULL");
  CHECK(fulcrum_model_nv(NULL) == -1);
  CHECK(fulcrum_model_nbodies(NULL) == -1);
  CHECK(fulcrum_model_floating(NULL) == -1);
  CHECK(fulcrum_model_njoints(NULL) == -1);
  CHECK(fulcrum_model_joint_name(NULL, 0) == NULL);
  CHECK(fulcrum_model_joint_qindex(NULL, 0) == -1);
  CHECK(fulcrum_model_joint_vindex(NULL, 0) == -1);
  CHECK(fulcrum_model_joint_index(NULL, "hip") == -1);
  CHECK(isnan(fulcrum_model_mass(NULL)));
  CHECK(fulcrum_model_gravity(NULL, g) != 0);
  CHECK(fulcrum_model_neutral(NULL, g) != 0);
  fulcrum_model_free(NULL);
  fulcrum_data_free(NULL);
  fulcrum_sim_free(NULL);
}

/* ---- dynamics identities ----------------------------------------------------- */

/* rnea(aba) = tau, M qdd + rnea(q, v, 0) = tau, M symmetric, on nstates random states. */
static void checkDynamics(const char* label, fulcrum_model* m, int nstates) {
  const int nq = fulcrum_model_nq(m), nv = fulcrum_model_nv(m);
  const int base = fulcrum_model_floating(m) == 1 ? 6 : 0;
  double *q = malloc(sizeof(double) * (size_t)nq), *v = malloc(sizeof(double) * (size_t)nv);
  double *tau = malloc(sizeof(double) * (size_t)nv), *qdd = malloc(sizeof(double) * (size_t)nv);
  double *tau2 = malloc(sizeof(double) * (size_t)nv), *bias = malloc(sizeof(double) * (size_t)nv);
  double *zero = calloc((size_t)nv, sizeof(double)), *M = malloc(sizeof(double) * (size_t)nv * (size_t)nv);
  fulcrum_data* d = fulcrum_data_new(m);
  int s, i, j, sym = 1;
  double err_inv = 0.0, err_mass = 0.0, scale = 1.0;
  CHECK(d != NULL);
  if (!d) return;
  for (s = 0; s < nstates; ++s) {
    randomState(m, q, v, tau);
    for (i = 0; i < base; ++i) tau[i] = 0.0; /* the free-flyer is passive */
    CHECK(fulcrum_aba(m, d, q, v, tau, qdd) == 0);
    CHECK(fulcrum_rnea(m, d, q, v, qdd, tau2) == 0);
    CHECK(fulcrum_rnea(m, d, q, v, zero, bias) == 0);
    CHECK(fulcrum_crba(m, d, q, M) == 0);
    scale = 1.0 + maxAbs(bias, nv);
    for (i = 0; i < nv; ++i) {
      double mq = 0.0;
      if (fabs(tau2[i] - tau[i]) / scale > err_inv) err_inv = fabs(tau2[i] - tau[i]) / scale;
      for (j = 0; j < nv; ++j) {
        mq += M[i * nv + j] * qdd[j];
        if (M[i * nv + j] != M[j * nv + i]) sym = 0;
      }
      if (fabs(mq + bias[i] - tau[i]) / scale > err_mass) err_mass = fabs(mq + bias[i] - tau[i]) / scale;
    }
    for (i = 0; i < nv; ++i) CHECK(M[i * nv + i] > 0.0);
  }
  if (err_inv > 1e-9 || err_mass > 1e-9 || !sym)
    fprintf(stderr, "%s: rnea(aba) error %.3g, M qdd + b error %.3g, symmetric %d\n", label, err_inv, err_mass, sym);
  CHECK(err_inv <= 1e-9);
  CHECK(err_mass <= 1e-9);
  CHECK(sym);
  fulcrum_data_free(d);
  free(q); free(v); free(tau); free(qdd); free(tau2); free(bias); free(zero); free(M);
}

static void testDynamics(void) {
  fulcrum_model* fixed = fulcrum_model_load_urdf(kPendulum, 0, NULL, 0);
  fulcrum_model* floating = fulcrum_model_load_urdf(kPendulum, 1, NULL, 0);
  const char* g1 = FULCRUM_SHARED_ROBOTS "/g1/g1_29dof_rev_1_0.urdf";
  CHECK(fixed && floating);
  if (!fixed || !floating) return;
  checkDynamics("pendulum fixed", fixed, 20);
  checkDynamics("pendulum floating", floating, 20);
  if (fileExists(g1)) {
    char err[512];
    fulcrum_model* m = fulcrum_model_load_urdf(g1, 1, err, sizeof err);
    CHECK(m != NULL);
    if (m) {
      CHECK(fulcrum_model_nv(m) == 35);
      CHECK(fulcrum_model_nq(m) == 36);
      checkDynamics("g1 floating", m, 50);
      fulcrum_model_free(m);
    }
  } else {
    printf("note: %s absent, the G1 checks are skipped\n", g1);
  }

  /* Fixed-base pendulum, hand check: M = I_upper about the hip + armature 0 =
   * Iyy + m d^2 = 0.1664 + 12 * 0.2^2; gravity torque at angle th:
   * -m g d sin(th) on the hip (positive th leans the upper link toward +x). */
  {
    fulcrum_data* d = fulcrum_data_new(fixed);
    const double th = 0.3, q[1] = {0.3}, zero[1] = {0.0};
    double M[1], tau[1], qdd[1];
    CHECK(fulcrum_crba(fixed, d, q, M) == 0);
    CHECK_NEAR(M[0], 0.1664 + 12.0 * 0.04, 1e-12);
    CHECK(fulcrum_rnea(fixed, d, q, zero, zero, tau) == 0);
    CHECK_NEAR(tau[0], -12.0 * 9.81 * 0.2 * sin(th), 1e-12);
    CHECK(fulcrum_aba(fixed, d, q, zero, zero, qdd) == 0);
    CHECK_NEAR(qdd[0], 12.0 * 9.81 * 0.2 * sin(th) / (0.1664 + 0.48), 1e-12);
    fulcrum_data_free(d);
  }

  /* Failure paths. */
  {
    fulcrum_data* d = fulcrum_data_new(floating);
    fulcrum_data* dfixed = fulcrum_data_new(fixed);
    double q[8] = {0, 0, 0, 1, 0, 0, 0, 0.2}, v[7] = {0}, tau[7] = {0}, out[7], M[49], c[3], vc[3], hg[6];
    CHECK(fulcrum_data_new(NULL) == NULL);
    CHECK_ERROR_HAS("model is NULL");
    CHECK(fulcrum_aba(floating, d, q, v, tau, out) == 0);
    /* Data of another model. */
    CHECK(fulcrum_aba(floating, dfixed, q, v, tau, out) != 0);
    CHECK_ERROR_HAS("another model");
    CHECK(fulcrum_rnea(floating, dfixed, q, v, tau, out) != 0);
    CHECK(fulcrum_crba(floating, dfixed, q, M) != 0);
    CHECK(fulcrum_centroidal(floating, dfixed, q, v, c, vc, hg) != 0);
    /* NULL handles and arrays. */
    CHECK(fulcrum_aba(NULL, d, q, v, tau, out) != 0);
    CHECK(fulcrum_aba(floating, NULL, q, v, tau, out) != 0);
    CHECK(fulcrum_aba(floating, d, NULL, v, tau, out) != 0);
    CHECK_ERROR_HAS("q is NULL");
    CHECK(fulcrum_aba(floating, d, q, NULL, tau, out) != 0);
    CHECK(fulcrum_aba(floating, d, q, v, NULL, out) != 0);
    CHECK(fulcrum_aba(floating, d, q, v, tau, NULL) != 0);
    CHECK(fulcrum_rnea(NULL, d, q, v, tau, out) != 0);
    CHECK(fulcrum_rnea(floating, d, q, v, NULL, out) != 0);
    CHECK(fulcrum_rnea(floating, d, q, v, tau, NULL) != 0);
    CHECK(fulcrum_crba(floating, NULL, q, M) != 0);
    CHECK(fulcrum_crba(floating, d, q, NULL) != 0);
    CHECK(fulcrum_centroidal(floating, d, NULL, v, c, vc, hg) != 0);
    CHECK(fulcrum_centroidal(floating, d, q, NULL, c, vc, hg) != 0);
    /* Non-finite inputs name the entry. */
    q[7] = NAN;
    CHECK(fulcrum_aba(floating, d, q, v, tau, out) != 0);
    CHECK_ERROR_HAS("q[7]");
    CHECK(fulcrum_crba(floating, d, q, M) != 0);
    CHECK(fulcrum_centroidal(floating, d, q, v, c, vc, hg) != 0);
    q[7] = 0.2;
    v[2] = INFINITY;
    CHECK(fulcrum_aba(floating, d, q, v, tau, out) != 0);
    CHECK_ERROR_HAS("v[2]");
    CHECK(fulcrum_rnea(floating, d, q, v, tau, out) != 0);
    v[2] = 0.0;
    tau[6] = NAN;
    CHECK(fulcrum_aba(floating, d, q, v, tau, out) != 0);
    CHECK_ERROR_HAS("tau[6]");
    CHECK(fulcrum_rnea(floating, d, q, v, tau, out) != 0); /* as a */
    CHECK_ERROR_HAS("a[6]");
    tau[6] = 0.0;
    /* A zero base quaternion. */
    q[3] = 0.0;
    CHECK(fulcrum_aba(floating, d, q, v, tau, out) != 0);
    CHECK_ERROR_HAS("quaternion");
    q[3] = 1.0;
    /* And the handle still works after the failures. */
    CHECK(fulcrum_aba(floating, d, q, v, tau, out) == 0);
    CHECK(maxAbs(out, 7) > 0.0);
    fulcrum_data_free(d);
    fulcrum_data_free(dfixed);
  }
  fulcrum_model_free(fixed);
  fulcrum_model_free(floating);
}

/* ---- centroidal: the pendulum's boxes by hand ----------------------------------- */

static void testCentroidal(void) {
  fulcrum_model* m = fulcrum_model_load_urdf(kPendulum, 1, NULL, 0);
  fulcrum_data* d = fulcrum_data_new(m);
  /* Base at the origin, upright; hip at th turning at w (rad/s); the base at rest. */
  const double th = 0.3, w = 0.7, s = sin(0.3), c = cos(0.3);
  const double q[8] = {0, 0, 0, 1, 0, 0, 0, 0.3}, v[7] = {0, 0, 0, 0, 0, 0, 0.7};
  /* Bodies: foot 0.5 kg at z 0.01, lower 1 kg at z 0.07, upper 12 kg at the hip
   * (z 0.12) + 0.2 (sin th, 0, cos th); the upper CoM moves at 0.2 w (cos th, 0, -sin th). */
  const double M = 13.5;
  const double xu = 0.2 * s, zu = 0.12 + 0.2 * c, vxu = 0.2 * w * c, vzu = -0.2 * w * s;
  const double xg = 12.0 * xu / M, zg = (0.5 * 0.01 + 1.0 * 0.07 + 12.0 * zu) / M;
  const double vxg = 12.0 * vxu / M, vzg = 12.0 * vzu / M;
  /* L_G, y: the upper link's spin Iyy w plus sum m ((r - r_G) x (v - v_G))_y,
   * (a x b)_y = a_z b_x - a_x b_z. */
  const double Ly = 0.1664 * w + 12.0 * ((zu - zg) * (vxu - vxg) - (xu - xg) * (vzu - vzg)) +
                    1.0 * ((0.07 - zg) * (0.0 - vxg) - (0.0 - xg) * (0.0 - vzg)) +
                    0.5 * ((0.01 - zg) * (0.0 - vxg) - (0.0 - xg) * (0.0 - vzg));
  double com[3], vcom[3], hg[6];
  (void)th;
  CHECK(m && d);
  if (!m || !d) return;
  CHECK(fulcrum_centroidal(m, d, q, v, com, vcom, hg) == 0);
  CHECK_NEAR(com[0], xg, 1e-14);
  CHECK_NEAR(com[1], 0.0, 1e-14);
  CHECK_NEAR(com[2], zg, 1e-14);
  CHECK_NEAR(vcom[0], vxg, 1e-14);
  CHECK_NEAR(vcom[1], 0.0, 1e-14);
  CHECK_NEAR(vcom[2], vzg, 1e-14);
  CHECK_NEAR(hg[0], 0.0, 1e-13);
  CHECK_NEAR(hg[1], Ly, 1e-13);
  CHECK_NEAR(hg[2], 0.0, 1e-13);
  CHECK_NEAR(hg[3], M * vxg, 1e-13);
  CHECK_NEAR(hg[4], 0.0, 1e-13);
  CHECK_NEAR(hg[5], M * vzg, 1e-13);
  /* Upright and at rest: r_G = (0, 0, 0.29) (the URDF's comment), no momentum. */
  {
    const double q0[8] = {0, 0, 0, 1, 0, 0, 0, 0}, v0[7] = {0};
    CHECK(fulcrum_centroidal(m, d, q0, v0, com, NULL, hg) == 0);
    CHECK_NEAR(com[2], 0.29, 1e-15);
    CHECK(maxAbs(hg, 6) == 0.0);
    CHECK(fulcrum_centroidal(m, d, q0, v0, NULL, NULL, NULL) == 0); /* outputs are optional */
  }
  fulcrum_data_free(d);
  fulcrum_model_free(m);
}

/* ---- simulations ------------------------------------------------------------------- */

static int isHashText(const char* h) {
  int k;
  if (strlen(h) != 18 || h[0] != '0' || h[1] != 'x') return 0;
  for (k = 2; k < 18; ++k)
    if (!((h[k] >= '0' && h[k] <= '9') || (h[k] >= 'a' && h[k] <= 'f'))) return 0;
  return 1;
}

static void testSimLoading(void) {
  char err[512];
  CHECK(fulcrum_sim_load(NULL, err, sizeof err) == NULL);
  CHECK(strstr(err, "NULL") != NULL);
  CHECK(fulcrum_sim_load("/no/such/scenario.yaml", err, sizeof err) == NULL);
  CHECK(strstr(err, "scenario.yaml") != NULL);
  CHECK(strcmp(err, fulcrum_last_error()) == 0);
  CHECK(fulcrum_sim_load(kBadKey, err, sizeof err) == NULL);
  CHECK(strstr(err, "no_such_section") != NULL);
  CHECK(strchr(err, '\n') == NULL); /* one line */
  CHECK(fulcrum_sim_load(kBadKey, NULL, 0) == NULL);
}

static void testSimBasics(void) {
  char err[512], h0[FULCRUM_HASH_SIZE], h1[FULCRUM_HASH_SIZE], h2[FULCRUM_HASH_SIZE];
  fulcrum_sim* s = fulcrum_sim_load(kFreeFall, err, sizeof err);
  fulcrum_sim* twin = fulcrum_sim_load(kFreeFall, NULL, 0);
  const fulcrum_model* m;
  double q[8], v[7], dt;
  CHECK(s != NULL && twin != NULL);
  if (!s || !twin) {
    fprintf(stderr, "load: %s\n", err);
    return;
  }
  CHECK(err[0] == '\0');
  m = fulcrum_sim_model(s);
  CHECK(m != NULL);
  CHECK(fulcrum_model_nq(m) == 8 && fulcrum_model_nv(m) == 7);
  CHECK_NEAR(fulcrum_model_mass(m), 13.5, 1e-12);
  fulcrum_model_free((fulcrum_model*)m); /* the sim's model: ignored */
  CHECK(fulcrum_model_nq(fulcrum_sim_model(s)) == 8);

  dt = fulcrum_sim_dt(s);
  CHECK(dt == 0.00025);
  CHECK(fulcrum_sim_control_every(s) == 4);
  CHECK(fulcrum_sim_planned_steps(s) == 3200); /* 0.8 s */
  CHECK(fulcrum_sim_step_count(s) == 0);
  CHECK(fulcrum_sim_time(s) == 0.0);
  CHECK(fulcrum_sim_control_due(s) == 1);
  CHECK(fulcrum_sim_nactuators(s) == 1);
  CHECK(fulcrum_sim_actuator_name(s, 0) != NULL && strcmp(fulcrum_sim_actuator_name(s, 0), "hip") == 0);
  CHECK(fulcrum_sim_actuator_joint(s, 0) == 0);
  CHECK(fulcrum_sim_actuator_mode(s, 0) == FULCRUM_ACTUATOR_VELOCITY);
  CHECK(fulcrum_sim_actuator_name(s, 1) == NULL);
  CHECK_ERROR_HAS("actuator index 1");
  CHECK(fulcrum_sim_actuator_joint(s, -1) == -1);
  CHECK(fulcrum_sim_actuator_mode(s, 1) == -1);
  CHECK(fulcrum_sim_nsoles(s) == 1);
  CHECK(fulcrum_sim_sole_name(s, 0) != NULL && strcmp(fulcrum_sim_sole_name(s, 0), "sole") == 0);
  CHECK(fulcrum_sim_sole_name(s, 1) == NULL);

  /* Initial state: the settled pose, hip at 0.1 rad, at rest. */
  CHECK(fulcrum_sim_get_state(s, q, v) == 0);
  CHECK(q[7] == 0.1);
  CHECK(q[3] == 1.0);
  CHECK(maxAbs(v, 7) == 0.0);
  CHECK(q[2] < 0.0 && q[2] > -5e-3); /* sunk by the static deflection of the sole's springs */

  CHECK(fulcrum_sim_state_hash(s, h0, sizeof h0) == 0);
  CHECK(isHashText(h0));
  CHECK(fulcrum_sim_step(s, 100) == 0);
  CHECK(fulcrum_sim_step_count(s) == 100);
  CHECK(fulcrum_sim_time(s) == 100 * dt);
  CHECK(fulcrum_sim_step(s, 0) == 0);
  CHECK(fulcrum_sim_step_count(s) == 100);
  CHECK(fulcrum_sim_step(s, -1) != 0);
  CHECK_ERROR_HAS("negative");
  CHECK(fulcrum_sim_state_hash(s, h1, sizeof h1) == 0);
  CHECK(isHashText(h1));
  CHECK(strcmp(h0, h1) != 0);
  /* Same scenario, same steps (in other chunks): the same bits. */
  CHECK(fulcrum_sim_step(twin, 37) == 0 && fulcrum_sim_step(twin, 63) == 0);
  CHECK(fulcrum_sim_state_hash(twin, h2, sizeof h2) == 0);
  CHECK(strcmp(h1, h2) == 0);
  /* A hash buffer too small. */
  CHECK(fulcrum_sim_state_hash(s, h2, 18) != 0);
  CHECK_ERROR_HAS("bytes");
  CHECK(fulcrum_sim_state_hash(s, NULL, 19) != 0);

  /* Flat state: save, step, restore, step again: the same bits. */
  {
    const long n = fulcrum_sim_state_size(s);
    double *st = malloc(sizeof(double) * (size_t)n), *st2 = malloc(sizeof(double) * (size_t)n);
    char ha[FULCRUM_HASH_SIZE], hb[FULCRUM_HASH_SIZE], hc[FULCRUM_HASH_SIZE];
    CHECK(n > 2 + 8 + 7);
    CHECK(fulcrum_sim_get_full_state(s, st, (size_t)n) == 0);
    CHECK(st[0] == 100.0);        /* step */
    CHECK(st[1] == 100 * dt);     /* t */
    CHECK(fulcrum_sim_get_full_state(s, st, (size_t)n - 1) != 0);
    CHECK_ERROR_HAS("entries");
    CHECK(fulcrum_sim_get_full_state(s, NULL, (size_t)n) != 0);
    CHECK(fulcrum_sim_step(s, 50) == 0);
    CHECK(fulcrum_sim_state_hash(s, ha, sizeof ha) == 0);
    CHECK(fulcrum_sim_set_full_state(s, st, (size_t)n) == 0);
    CHECK(fulcrum_sim_step_count(s) == 100);
    CHECK(fulcrum_sim_state_hash(s, hb, sizeof hb) == 0);
    CHECK(strcmp(hb, h1) == 0);
    CHECK(fulcrum_sim_step(s, 50) == 0);
    CHECK(fulcrum_sim_state_hash(s, hc, sizeof hc) == 0);
    CHECK(strcmp(ha, hc) == 0);
    /* Bad states are refused and change nothing. */
    memcpy(st2, st, sizeof(double) * (size_t)n);
    st2[2 + 7] = NAN; /* q[7] */
    CHECK(fulcrum_sim_set_full_state(s, st2, (size_t)n) != 0);
    CHECK(strlen(fulcrum_last_error()) > 0);
    CHECK(fulcrum_sim_set_full_state(s, st, (size_t)n + 1) != 0);
    CHECK(fulcrum_sim_set_full_state(s, NULL, (size_t)n) != 0);
    CHECK(fulcrum_sim_state_hash(s, hb, sizeof hb) == 0);
    CHECK(strcmp(ha, hb) == 0);
    free(st);
    free(st2);
  }

  /* Sensors against the state: step1 at a control step reads them from it. */
  {
    double qe[1], ve[1], quat[4], gyro[3], w[6], zs[3], zw[3], fn, sw[6], cop[3], fn2;
    int valid, status, npts;
    CHECK(fulcrum_sim_step(s, 50) == 0);
    CHECK(fulcrum_sim_step_count(s) == 200);
    CHECK(fulcrum_sim_control_due(s) == 1);
    CHECK(fulcrum_sim_step1(s) == 0);
    CHECK(fulcrum_sim_step1(s) == 0); /* twice is once */
    CHECK(fulcrum_sim_get_state(s, q, v) == 0);
    CHECK(fulcrum_sim_sensor_time(s) == 200 * dt);
    CHECK(fulcrum_sim_encoders(s, qe, ve) == 0);
    CHECK(qe[0] == q[7] && ve[0] == v[6]);
    CHECK(fulcrum_sim_encoders(s, NULL, ve) == 0);
    CHECK(fulcrum_sim_imu(s, quat, gyro) == 0);
    CHECK_NEAR(quat[0], q[3], 1e-15);
    CHECK_NEAR(quat[1], q[4], 1e-15);
    CHECK_NEAR(quat[2], q[5], 1e-15);
    CHECK_NEAR(quat[3], q[6], 1e-15);
    CHECK(gyro[0] == v[0] && gyro[1] == v[1] && gyro[2] == v[2]);
    /* Standing: the sole carries the weight (13.5 kg, early in the fall). */
    CHECK(fulcrum_sim_sole_wrench(s, 0, sw, cop, &fn2, &status, &npts) == 0);
    CHECK(status == FULCRUM_CONTACT_TOUCHING);
    CHECK(npts == 4);
    CHECK_NEAR(fn2, 13.5 * 9.81, 0.02 * 13.5 * 9.81);
    CHECK_NEAR(sw[5], fn2, 1e-9 * fn2); /* flat ground: the normal is world z */
    CHECK(fabs(cop[0]) < 0.05 && fabs(cop[1]) < 0.025 && fabs(cop[2] - q[2]) < 1e-4); /* on the sole */
    CHECK(fulcrum_sim_ft(s, 0, w, zs, zw, &fn, &valid) == 0);
    CHECK(valid == 1);
    CHECK(fn > 0.9 * 13.5 * 9.81 && fn < 1.1 * 13.5 * 9.81);
    CHECK_NEAR(w[5], -fn, 1e-9 * fn); /* foot -> ground, sensor z up: pushing down */
    CHECK(zs[2] == 0.0);
    CHECK(fabs(zs[0]) < 0.05 && fabs(zs[1]) < 0.025);
    CHECK(fulcrum_sim_ft(s, 0, NULL, NULL, NULL, NULL, NULL) == 0);
    CHECK(fulcrum_sim_ft(s, 1, w, zs, zw, &fn, &valid) != 0);
    CHECK_ERROR_HAS("sole index 1");
    CHECK(fulcrum_sim_sole_wrench(s, -1, sw, cop, &fn2, &status, &npts) != 0);
    CHECK(fulcrum_sim_step2(s) == 0);
    CHECK(fulcrum_sim_step_count(s) == 201);
    CHECK(fulcrum_sim_control_due(s) == 0);
  }

  /* Commands: the scenario's controller writes them; bad ones are refused. */
  {
    double val[1], rate[1], tau[7];
    CHECK(fulcrum_sim_get_commands(s, val, rate, 1) == 0);
    CHECK(isfinite(val[0]));
    CHECK(fulcrum_sim_get_commands(s, val, rate, 2) != 0);
    CHECK(fulcrum_sim_set_command(s, 0, NAN, 0.0) != 0);
    CHECK_ERROR_HAS("not finite");
    CHECK(fulcrum_sim_set_command(s, 0, 0.5, INFINITY) != 0);
    CHECK(fulcrum_sim_set_command(s, 1, 0.5, 0.0) != 0);
    CHECK(fulcrum_sim_set_command(s, -1, 0.5, 0.0) != 0);
    CHECK(fulcrum_sim_get_commands(s, rate, NULL, 1) == 0);
    CHECK(rate[0] == val[0]); /* unchanged */
    CHECK(fulcrum_sim_set_command(s, 0, 0.25, 0.0) == 0);
    CHECK(fulcrum_sim_get_commands(s, val, NULL, 1) == 0);
    CHECK(val[0] == 0.25);
    val[0] = NAN;
    CHECK(fulcrum_sim_set_commands(s, val, NULL, 1) != 0);
    CHECK_ERROR_HAS("values[0]");
    val[0] = -0.5;
    rate[0] = NAN;
    CHECK(fulcrum_sim_set_commands(s, val, rate, 1) != 0);
    CHECK(fulcrum_sim_set_commands(s, val, NULL, 2) != 0);
    CHECK_ERROR_HAS("1 actuators");
    CHECK(fulcrum_sim_get_commands(s, val, NULL, 1) == 0);
    CHECK(val[0] == 0.25); /* unchanged by the failures */
    val[0] = -0.5;
    rate[0] = 0.0;
    CHECK(fulcrum_sim_set_commands(s, val, rate, 1) == 0);
    CHECK(fulcrum_sim_get_commands(s, val, NULL, 1) == 0);
    CHECK(val[0] == -0.5);
    CHECK(fulcrum_sim_joint_torques(s, tau) == 0);
    CHECK(maxAbs(tau, 6) == 0.0); /* no actuator on the free-flyer */
    CHECK(fulcrum_sim_joint_torques(s, NULL) != 0);
  }

  /* Detaching and re-attaching the scenario's controller changes nothing. */
  {
    fulcrum_sim* a = fulcrum_sim_load(kFreeFall, NULL, 0);
    fulcrum_sim* b = fulcrum_sim_load(kFreeFall, NULL, 0);
    char ha[FULCRUM_HASH_SIZE], hb[FULCRUM_HASH_SIZE];
    CHECK(fulcrum_sim_set_external_control(b, 1) == 0);
    CHECK(fulcrum_sim_set_external_control(b, 0) == 0);
    CHECK(fulcrum_sim_step(a, 400) == 0 && fulcrum_sim_step(b, 400) == 0);
    CHECK(fulcrum_sim_state_hash(a, ha, sizeof ha) == 0 && fulcrum_sim_state_hash(b, hb, sizeof hb) == 0);
    CHECK(strcmp(ha, hb) == 0);
    /* Detached, the commands are held: the hash differs from the scenario's run. */
    CHECK(fulcrum_sim_set_external_control(b, 1) == 0);
    CHECK(fulcrum_sim_set_command(b, 0, 2.0, 0.0) == 0);
    CHECK(fulcrum_sim_step(a, 100) == 0 && fulcrum_sim_step(b, 100) == 0);
    CHECK(fulcrum_sim_state_hash(a, ha, sizeof ha) == 0 && fulcrum_sim_state_hash(b, hb, sizeof hb) == 0);
    CHECK(strcmp(ha, hb) != 0);
    {
      double val[1];
      CHECK(fulcrum_sim_get_commands(b, val, NULL, 1) == 0);
      CHECK(val[0] == 2.0);
    }
    fulcrum_sim_free(a);
    fulcrum_sim_free(b);
  }
  fulcrum_sim_free(s);
  fulcrum_sim_free(twin);
}

/* The step split, with the scenario's push, equals whole steps bit for bit. */
static void testStepSplit(void) {
  fulcrum_sim* a = fulcrum_sim_load(kHold, NULL, 0);
  fulcrum_sim* b = fulcrum_sim_load(kHold, NULL, 0);
  fulcrum_sim* c = fulcrum_sim_load(kHold, NULL, 0);
  char ha[FULCRUM_HASH_SIZE], hb[FULCRUM_HASH_SIZE], hc[FULCRUM_HASH_SIZE];
  long k;
  const long n = 2400; /* 0.6 s: through the push at 0.5-0.55 s */
  CHECK(a && b && c);
  if (!a || !b || !c) return;
  CHECK(fulcrum_sim_set_external_control(a, 1) == 0 && fulcrum_sim_set_external_control(b, 1) == 0);
  CHECK(fulcrum_sim_set_command(a, 0, 1.5, 0.0) == 0 && fulcrum_sim_set_command(b, 0, 1.5, 0.0) == 0);
  CHECK(fulcrum_sim_step(a, n) == 0);
  for (k = 0; k < n; ++k) {
    if (fulcrum_sim_step1(b) != 0) break;
    if (fulcrum_sim_step2(b) != 0) break;
  }
  CHECK(fulcrum_sim_step_count(b) == n);
  CHECK(fulcrum_sim_state_hash(a, ha, sizeof ha) == 0 && fulcrum_sim_state_hash(b, hb, sizeof hb) == 0);
  CHECK(strcmp(ha, hb) == 0);
  /* step2 alone runs step1 first; a step1 followed by fulcrum_sim_step finishes that step. */
  CHECK(fulcrum_sim_set_external_control(c, 1) == 0 && fulcrum_sim_set_command(c, 0, 1.5, 0.0) == 0);
  for (k = 0; k < n / 2; ++k)
    if (fulcrum_sim_step2(c) != 0) break;
  CHECK(fulcrum_sim_step1(c) == 0);
  CHECK(fulcrum_sim_step(c, n / 2) == 0);
  CHECK(fulcrum_sim_step_count(c) == n);
  CHECK(fulcrum_sim_state_hash(c, hc, sizeof hc) == 0);
  CHECK(strcmp(ha, hc) == 0);
  /* The actuator applied exactly the held torque. */
  {
    double tau[7];
    CHECK(fulcrum_sim_actuator_mode(a, 0) == FULCRUM_ACTUATOR_TORQUE);
    CHECK(fulcrum_sim_joint_torques(a, tau) == 0);
    CHECK(tau[6] == 1.5);
  }
  fulcrum_sim_free(a);
  fulcrum_sim_free(b);
  fulcrum_sim_free(c);
}

/* An external PD controller on the hip encoder holds the pendulum up; the
 * scenario alone (torque 0) lets the upper link fall. */
static void testExternalController(void) {
  fulcrum_sim* free_run = fulcrum_sim_load(kHold, NULL, 0);
  fulcrum_sim* s = fulcrum_sim_load(kHold, NULL, 0);
  const double kp = 60.0, kd = 6.0; /* N m/rad, N m s/rad; gravity's stiffness is 12 * 9.81 * 0.2 = 23.5 */
  double q[8], v[7], worst_tilt = 0.0, peak_hip = 0.0;
  long steps, k;
  int updates = 0, min_points = 4;
  CHECK(free_run && s);
  if (!free_run || !s) return;
  steps = fulcrum_sim_planned_steps(s);
  CHECK(steps == 8000);

  /* Without control: the upper link falls far past its 0.1 rad lean. */
  for (k = 0; k < steps; k += 100) {
    if (fulcrum_sim_step(free_run, 100) != 0) break;
    CHECK(fulcrum_sim_get_state(free_run, q, v) == 0);
    if (fabs(q[7]) > peak_hip) peak_hip = fabs(q[7]);
  }
  CHECK(peak_hip > 1.0);

  /* With the PD (at the control rate, between step1 and step2). */
  peak_hip = 0.0;
  CHECK(fulcrum_sim_set_external_control(s, 1) == 0);
  for (k = 0; k < steps; ++k) {
    int npts;
    if (fulcrum_sim_step1(s) != 0) break;
    if (fulcrum_sim_control_due(s) == 1) {
      double qe[1], ve[1];
      CHECK(fulcrum_sim_encoders(s, qe, ve) == 0);
      CHECK(fulcrum_sim_set_command(s, 0, -kp * qe[0] - kd * ve[0], 0.0) == 0);
      ++updates;
    }
    if (fulcrum_sim_step2(s) != 0) break;
    CHECK(fulcrum_sim_get_state(s, q, v) == 0);
    if (fabs(q[7]) > peak_hip) peak_hip = fabs(q[7]);
    /* Base tilt: 2 acos(w). */
    if (2.0 * acos(fmin(1.0, fabs(q[3]))) > worst_tilt) worst_tilt = 2.0 * acos(fmin(1.0, fabs(q[3])));
    CHECK(fulcrum_sim_sole_wrench(s, 0, NULL, NULL, NULL, NULL, &npts) == 0);
    if (npts < min_points) min_points = npts;
  }
  CHECK(fulcrum_sim_step_count(s) == steps);
  CHECK(updates == steps / 4);
  CHECK(fulcrum_sim_get_state(s, q, v) == 0);
  printf("external PD: hip %.3g rad, %.3g rad/s at t = %g s; peak |hip| %.3g; worst base tilt %.3g rad; min sole points %d\n",
         q[7], v[6], fulcrum_sim_time(s), peak_hip, worst_tilt, min_points);
  CHECK(fabs(q[7]) < 1e-3);
  CHECK(fabs(v[6]) < 1e-2);
  CHECK(peak_hip <= 0.1 + 1e-9); /* it never leans more than at the start */
  CHECK(worst_tilt < 0.05);      /* the foot stays (nearly) flat: the PD's reaction rocks it by ~1 deg */
  CHECK(2.0 * acos(fmin(1.0, fabs(q[3]))) < 1e-3);
  CHECK(min_points == 4);
  fulcrum_sim_free(free_run);
  fulcrum_sim_free(s);
}

static void testDivergence(void) {
  fulcrum_sim* s = fulcrum_sim_load(kDiverge, NULL, 0);
  double q[8], v[7];
  long n;
  int k, finite = 1;
  CHECK(s != NULL);
  if (!s) return;
  n = fulcrum_sim_planned_steps(s);
  CHECK(fulcrum_sim_step(s, n) == FULCRUM_DIVERGED);
  CHECK(strlen(fulcrum_last_error()) > 0);
  CHECK(strchr(fulcrum_last_error(), '\n') == NULL);
  printf("diverged: %s\n", fulcrum_last_error());
  CHECK(fulcrum_sim_step_count(s) >= 40); /* the push starts at step 40 */
  CHECK(fulcrum_sim_step_count(s) < n);
  CHECK(fulcrum_sim_get_state(s, q, v) == 0);
  for (k = 0; k < 8; ++k) finite = finite && isfinite(q[k]);
  for (k = 0; k < 7; ++k) finite = finite && isfinite(v[k]);
  CHECK(finite); /* left at the last good step */
  /* Again: it stays diverged, also through the step split. */
  CHECK(fulcrum_sim_step(s, 1) == FULCRUM_DIVERGED);
  CHECK(fulcrum_sim_step2(s) == FULCRUM_DIVERGED);
  fulcrum_sim_free(s);
}

static void testSimNullHandles(void) {
  double x[8];
  int i;
  char h[FULCRUM_HASH_SIZE];
  CHECK(fulcrum_sim_model(NULL) == NULL);
  CHECK_ERROR_HAS("sim is NULL");
  CHECK(fulcrum_sim_step(NULL, 1) != 0);
  CHECK(fulcrum_sim_step1(NULL) != 0);
  CHECK(fulcrum_sim_step2(NULL) != 0);
  CHECK(fulcrum_sim_control_due(NULL) == -1);
  CHECK(fulcrum_sim_set_external_control(NULL, 1) != 0);
  CHECK(fulcrum_sim_step_count(NULL) == -1);
  CHECK(fulcrum_sim_planned_steps(NULL) == -1);
  CHECK(isnan(fulcrum_sim_time(NULL)));
  CHECK(isnan(fulcrum_sim_dt(NULL)));
  CHECK(fulcrum_sim_control_every(NULL) == -1);
  CHECK(fulcrum_sim_get_state(NULL, x, x) != 0);
  CHECK(fulcrum_sim_state_hash(NULL, h, sizeof h) != 0);
  CHECK(fulcrum_sim_state_size(NULL) == -1);
  CHECK(fulcrum_sim_get_full_state(NULL, x, 8) != 0);
  CHECK(fulcrum_sim_set_full_state(NULL, x, 8) != 0);
  CHECK(fulcrum_sim_nactuators(NULL) == -1);
  CHECK(fulcrum_sim_actuator_name(NULL, 0) == NULL);
  CHECK(fulcrum_sim_actuator_joint(NULL, 0) == -1);
  CHECK(fulcrum_sim_actuator_mode(NULL, 0) == -1);
  CHECK(fulcrum_sim_set_command(NULL, 0, 0.0, 0.0) != 0);
  CHECK(fulcrum_sim_set_commands(NULL, x, NULL, 1) != 0);
  CHECK(fulcrum_sim_get_commands(NULL, x, NULL, 1) != 0);
  CHECK(fulcrum_sim_joint_torques(NULL, x) != 0);
  CHECK(fulcrum_sim_nsoles(NULL) == -1);
  CHECK(fulcrum_sim_sole_name(NULL, 0) == NULL);
  CHECK(isnan(fulcrum_sim_sensor_time(NULL)));
  CHECK(fulcrum_sim_ft(NULL, 0, x, NULL, NULL, NULL, &i) != 0);
  CHECK(fulcrum_sim_imu(NULL, x, NULL) != 0);
  CHECK(fulcrum_sim_encoders(NULL, x, x) != 0);
  CHECK(fulcrum_sim_sole_wrench(NULL, 0, x, NULL, NULL, NULL, NULL) != 0);
}

/* The value of "key" in a JSON text (a string or a number), copied into out;
 * 0 when absent. Enough for summary.json's flat top-level members. */
static int jsonMember(const char* text, const char* key, char* out, size_t size) {
  char pattern[64];
  const char* p;
  size_t n = 0;
  snprintf(pattern, sizeof pattern, "\"%s\":", key);
  p = strstr(text, pattern);
  if (!p) return 0;
  p += strlen(pattern);
  while (*p == ' ') ++p;
  if (*p == '"') ++p;
  while (*p && *p != '"' && *p != ',' && *p != '\n' && n + 1 < size) out[n++] = *p++;
  out[n] = '\0';
  return 1;
}

/* c_api_test --cli-summary SUMMARY.json SCENARIO.yaml STEPS: the summary that
 * `fulcrum run SCENARIO --duration D` wrote says STEPS steps and the state
 * hash the C API has after STEPS steps of the same scenario. */
static int compareWithCli(const char* summary_path, const char* scenario, long steps) {
  static char text[1 << 16];
  char hash[FULCRUM_HASH_SIZE], value[64], err[512];
  size_t n;
  fulcrum_sim* s;
  FILE* f = fopen(summary_path, "r");
  CHECK(f != NULL);
  if (!f) return 1;
  n = fread(text, 1, sizeof text - 1, f);
  text[n] = '\0';
  fclose(f);
  CHECK(jsonMember(text, "steps", value, sizeof value));
  CHECK(atol(value) == steps);
  s = fulcrum_sim_load(scenario, err, sizeof err);
  CHECK(s != NULL);
  if (!s) return 1;
  CHECK(fulcrum_sim_step(s, steps) == 0);
  CHECK(fulcrum_sim_state_hash(s, hash, sizeof hash) == 0);
  CHECK(jsonMember(text, "state_hash", value, sizeof value));
  printf("%s after %ld steps: C API %s, fulcrum run's summary.json %s\n", scenario, steps, hash, value);
  CHECK(strcmp(hash, value) == 0);
  fulcrum_sim_free(s);
  printf("%d checks, %d failed\n", g_checks, g_failures);
  return g_failures == 0 ? 0 : 1;
}

/* The one table of contact status names (shared with Python, the CLI, the logs). */
static void testContactStatusNames(void) {
  CHECK(strcmp(fulcrum_contact_status_name(FULCRUM_CONTACT_LIFTED), "lifted") == 0);
  CHECK(strcmp(fulcrum_contact_status_name(FULCRUM_CONTACT_TOUCHING), "touching") == 0);
  CHECK(strcmp(fulcrum_contact_status_name(FULCRUM_CONTACT_SLIDING), "sliding") == 0);
  CHECK(strcmp(fulcrum_contact_status_name(FULCRUM_CONTACT_PARTIAL), "partial") == 0);
  CHECK(strcmp(fulcrum_contact_status_name(4), "unknown") == 0);
  CHECK(strcmp(fulcrum_contact_status_name(-1), "unknown") == 0);
}

/* A slab sliding down a 30 deg incline (friction 0.3) on its four corners:
 * status SLIDING with 4 points in contact, moving down the slope. */
static void testSlidingSole(void) {
  char err[512];
  fulcrum_sim* s = fulcrum_sim_load(kSlab, err, sizeof err);
  CHECK(s != NULL);
  if (!s) return;
  const long n = fulcrum_sim_planned_steps(s);
  CHECK(n == 2000);
  CHECK(fulcrum_sim_step(s, n) == 0);
  int status = -1, npts = -1;
  double fn = 0.0, q[7], v[6];
  CHECK(fulcrum_sim_sole_wrench(s, 0, NULL, NULL, &fn, &status, &npts) == 0);
  CHECK(status == FULCRUM_CONTACT_SLIDING);
  CHECK(npts == 4);
  CHECK(strcmp(fulcrum_contact_status_name(status), "sliding") == 0);
  /* The normal force carries the slab: m g cos 30 deg = 2 * 9.81 * 0.866 = 16.99 N (within 5 %). */
  CHECK_NEAR(fn, 2.0 * 9.81 * cos(kPi / 6.0), 0.05 * 17.0);
  CHECK(fulcrum_sim_get_state(s, q, v) == 0);
  /* Down the slope: the ground's +x is (cos 30, 0, -sin 30) in the world. */
  CHECK(q[0] * cos(kPi / 6.0) - q[2] * sin(kPi / 6.0) > 0.01);
  fulcrum_sim_free(s);
}

/* Collision geometry (robot.collisions): the ball dropped onto the floor
 * rests on its one sphere at the static sink m g / k; the geometry is named
 * "LINK/collision[i]"; out-of-range indices are refused. */
static void testCollisionGeometry(void) {
  char err[512];
  fulcrum_sim* s = fulcrum_sim_load(FULCRUM_SOURCE_DIR "/tests/data/collision/ball_drop.yaml", err, sizeof err);
  CHECK(s != NULL);
  if (!s) {
    fprintf(stderr, "load: %s\n", err);
    return;
  }
  CHECK(fulcrum_sim_num_geometries(s) == 1);
  CHECK(fulcrum_sim_geometry_name(s, 0) != NULL && strcmp(fulcrum_sim_geometry_name(s, 0), "ball/collision[0]") == 0);
  CHECK(fulcrum_sim_geometry_name(s, 1) == NULL);
  CHECK(strstr(fulcrum_last_error(), "geometry index 1 out of range [0, 1)") != NULL);
  CHECK(fulcrum_sim_step(s, fulcrum_sim_planned_steps(s)) == 0);
  int touching = -1;
  double depth = 0.0, f[3] = {0, 0, 0};
  CHECK(fulcrum_sim_geometry_contact(s, 0, &touching, &depth, f) == 0);
  CHECK(touching == 1);
  CHECK_NEAR(depth, 9.81 / 1.0e5, 1e-9);
  CHECK_NEAR(f[2], 9.81, 1e-6);
  CHECK_NEAR(f[0], 0.0, 1e-9);
  CHECK(fulcrum_sim_geometry_contact(s, -1, NULL, NULL, NULL) != 0);
  CHECK(fulcrum_sim_num_geometries(NULL) == -1);
  fulcrum_sim_free(s);
}

/* The C API in a host that switched to a comma-decimal locale
 * (setlocale(LC_ALL, "de_DE.UTF-8")): the scenario loads and runs to the same
 * state hash as under "C". Returns 77 (ctest: skipped) when the locale is not
 * installed, unless CI=true (then it is a failure). */
static int testLocale(void) {
  char h_c[FULCRUM_HASH_SIZE], h_de[FULCRUM_HASH_SIZE], err[512], buf[16];
  fulcrum_sim* s = fulcrum_sim_load(kHold, err, sizeof err);
  CHECK(s != NULL);
  if (!s) return 1;
  CHECK(fulcrum_sim_step(s, 400) == 0);
  CHECK(fulcrum_sim_state_hash(s, h_c, sizeof h_c) == 0);
  fulcrum_sim_free(s);
  if (!setlocale(LC_ALL, "de_DE.UTF-8")) {
    const char* ci = getenv("CI");
    fprintf(stderr, "de_DE.UTF-8 is not installed (scripts/setup.sh generates it)\n");
    return ci && strcmp(ci, "true") == 0 ? 1 : 77;
  }
  snprintf(buf, sizeof buf, "%.1f", 0.5);
  CHECK(strcmp(buf, "0,5") == 0); /* the locale really has a decimal comma */
  s = fulcrum_sim_load(kHold, err, sizeof err);
  if (!s) fprintf(stderr, "under de_DE.UTF-8: %s\n", err);
  CHECK(s != NULL);
  if (s) {
    CHECK(fulcrum_sim_step(s, 400) == 0);
    CHECK(fulcrum_sim_state_hash(s, h_de, sizeof h_de) == 0);
    CHECK(strcmp(h_c, h_de) == 0);
    CHECK(fabs(fulcrum_sim_dt(s) - 0.00025) == 0.0);
    fulcrum_sim_free(s);
  }
  setlocale(LC_ALL, "C");
  printf("%d checks, %d failed\n", g_checks, g_failures);
  return g_failures == 0 ? 0 : 1;
}

/* The flat state is the whole state: after fulcrum_sim_set_full_state(x) the
 * future depends only on x, whatever was pending (a push applied by step1, the
 * inputs of a diverged step), and a diverged step changes no entry of it. */
static const char* const kPush = FULCRUM_SOURCE_DIR "/scenarios/humanoid_push_one_leg.yaml";

static void hashAfter(fulcrum_sim* s, const double* x, long n, long steps, char* out) {
  CHECK(fulcrum_sim_set_full_state(s, x, (size_t)n) == FULCRUM_OK);
  CHECK(fulcrum_sim_step(s, steps) == FULCRUM_OK);
  CHECK(fulcrum_sim_state_hash(s, out, FULCRUM_HASH_SIZE) == FULCRUM_OK);
}

static void testSetStateDropsPendingInputs(void) {
  fulcrum_sim *a = fulcrum_sim_load(kPush, NULL, 0), *b = fulcrum_sim_load(kPush, NULL, 0);
  char ha[FULCRUM_HASH_SIZE], hb[FULCRUM_HASH_SIZE];
  double *x;
  long n;
  CHECK(a != NULL && b != NULL);
  if (!a || !b) return;
  n = fulcrum_sim_state_size(a);
  x = (double*)malloc(sizeof(double) * (size_t)n);
  /* 2 steps into the push (t = 1 s), step1 (which applies it), set the state back. */
  CHECK(fulcrum_sim_step(a, 4002) == FULCRUM_OK);
  CHECK(fulcrum_sim_get_full_state(a, x, (size_t)n) == FULCRUM_OK);
  CHECK(fulcrum_sim_step1(a) == FULCRUM_OK);
  hashAfter(a, x, n, 200, ha);
  CHECK(fulcrum_sim_step(b, 4002) == FULCRUM_OK);
  hashAfter(b, x, n, 200, hb);
  printf("push branch: after step1 + set_state %s, fresh %s\n", ha, hb);
  CHECK(strcmp(ha, hb) == 0);
  free(x);
  fulcrum_sim_free(a);
  fulcrum_sim_free(b);
}

static void testDivergedStepChangesNothing(void) {
  fulcrum_sim *a = fulcrum_sim_load(kDiverge, NULL, 0), *b = fulcrum_sim_load(kDiverge, NULL, 0);
  char ha[FULCRUM_HASH_SIZE], hb[FULCRUM_HASH_SIZE], h0[FULCRUM_HASH_SIZE];
  double *x, *before, *after;
  long n, k;
  int r = FULCRUM_OK, same = 1;
  CHECK(a != NULL && b != NULL);
  if (!a || !b) return;
  n = fulcrum_sim_state_size(a);
  x = (double*)malloc(sizeof(double) * (size_t)n);
  before = (double*)malloc(sizeof(double) * (size_t)n);
  after = (double*)malloc(sizeof(double) * (size_t)n);
  CHECK(fulcrum_sim_step(a, 30) == FULCRUM_OK); /* before the push (step 40) */
  CHECK(fulcrum_sim_get_full_state(a, x, (size_t)n) == FULCRUM_OK);
  while (r == FULCRUM_OK && fulcrum_sim_step_count(a) < fulcrum_sim_planned_steps(a)) {
    CHECK(fulcrum_sim_get_full_state(a, before, (size_t)n) == FULCRUM_OK);
    CHECK(fulcrum_sim_state_hash(a, h0, sizeof h0) == FULCRUM_OK);
    r = fulcrum_sim_step(a, 1);
  }
  CHECK(r == FULCRUM_DIVERGED);
  /* Split too: step1, then step2 diverges again. */
  CHECK(fulcrum_sim_step1(a) == FULCRUM_OK);
  CHECK(fulcrum_sim_step2(a) == FULCRUM_DIVERGED);
  CHECK(fulcrum_sim_get_full_state(a, after, (size_t)n) == FULCRUM_OK);
  for (k = 0; k < n; ++k) same = same && memcmp(&before[k], &after[k], sizeof(double)) == 0;
  CHECK(same); /* every entry bit for bit */
  CHECK(fulcrum_sim_state_hash(a, ha, sizeof ha) == FULCRUM_OK);
  CHECK(strcmp(ha, h0) == 0);
  /* After the diverged steps, back to x: the push they tried does not linger. */
  hashAfter(a, x, n, 5, ha);
  CHECK(fulcrum_sim_step(b, 30) == FULCRUM_OK);
  hashAfter(b, x, n, 5, hb);
  CHECK(strcmp(ha, hb) == 0);
  free(x);
  free(before);
  free(after);
  fulcrum_sim_free(a);
  fulcrum_sim_free(b);
}

/* Gravity of a loaded model is settable; a sim's model is not. */
static void testModelGravity(void) {
  fulcrum_model* m = fulcrum_model_load_urdf(kPendulum, 0, NULL, 0);
  fulcrum_sim* s = fulcrum_sim_load(kHold, NULL, 0);
  const double moon[3] = {0.0, 0.0, -1.62}, bad[3] = {0.0, NAN, 0.0};
  double g[3] = {0, 0, 0};
  CHECK(m != NULL && s != NULL);
  if (!m || !s) return;
  CHECK(fulcrum_model_set_gravity(m, moon) == FULCRUM_OK);
  CHECK(fulcrum_model_gravity(m, g) == FULCRUM_OK);
  CHECK(g[0] == 0.0 && g[1] == 0.0 && g[2] == -1.62);
  CHECK(fulcrum_model_set_gravity(m, bad) != FULCRUM_OK);
  CHECK_ERROR_HAS("g[1] is not finite");
  CHECK(fulcrum_model_gravity(m, g) == FULCRUM_OK && g[2] == -1.62); /* unchanged */
  CHECK(fulcrum_model_set_gravity(NULL, moon) != FULCRUM_OK);
  CHECK_ERROR_HAS("model is NULL");
  CHECK(fulcrum_model_set_gravity((fulcrum_model*)fulcrum_sim_model(s), moon) != FULCRUM_OK);
  CHECK_ERROR_HAS("read-only");
  fulcrum_model_free(m);
  fulcrum_sim_free(s);
}

int main(int argc, char** argv) {
  if (argc == 5 && strcmp(argv[1], "--cli-summary") == 0) return compareWithCli(argv[2], argv[3], atol(argv[4]));
  if (argc == 2 && strcmp(argv[1], "--locale") == 0) return testLocale();
  if (argc != 1) {
    fprintf(stderr, "usage: %s [--cli-summary SUMMARY.json SCENARIO.yaml STEPS | --locale]\n", argv[0]);
    return 2;
  }
  testVersionAndErrors();
  testModelLoading();
  testDynamics();
  testCentroidal();
  testSimLoading();
  testSimBasics();
  testStepSplit();
  testExternalController();
  testDivergence();
  testSetStateDropsPendingInputs();
  testDivergedStepChangesNothing();
  testModelGravity();
  testSimNullHandles();
  testContactStatusNames();
  testSlidingSole();
  testCollisionGeometry();
  printf("%d checks, %d failed\n", g_checks, g_failures);
  return g_failures == 0 ? 0 : 1;
}
