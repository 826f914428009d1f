/* A Cyclone DDS subscriber built from dynavoid's own IDL (idl/Header.idl,
 * VehicleState.idl, ObstacleArray.idl, generated with `idlc -t`): it reads
 * dynavoid/vehicle_state and dynavoid/obstacles written by dynavoid's Fast DDS
 * processes flying config/scenarios/smoke.yaml in oracle mode, and checks every
 * sample against what that scenario must produce (DESIGN.md 4a: @final types are
 * XCDR1, type names dynavoid::msg::X, topic names as-is).
 *
 *   cyclone_sub DOMAIN TIMEOUT_S MIN_STATES MIN_OBSTACLE_SETS MIN_X
 *
 * Exit 0 when at least MIN_STATES vehicle states and MIN_OBSTACLE_SETS non-empty
 * obstacle sets arrived within TIMEOUT_S, the vehicle_state samples show the
 * vehicle past x = MIN_X (m, on its way to the waypoint at x = 7), and every sample
 * passed; 1 otherwise (the
 * first failed check is printed); 2 on bad usage. The network comes from
 * CYCLONEDDS_URI (the test points it at 127.0.0.1). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ObstacleArray.h"
#include "VehicleState.h"
#include "dds/dds.h"

#define MAX_SAMPLES 32

/* smoke.yaml: the static box and the reciprocating ellipsoid. */
static const float kBoxCenter[3] = {3.5f, 1.8f, 1.0f};
static const float kBoxHalf[3] = {0.5f, 0.5f, 1.0f};
static const float kEllipsoidX = 5.0f, kEllipsoidZ = 0.9f, kEllipsoidHalfY = 3.5f;
static const float kEllipsoidHalf[3] = {0.25f, 0.25f, 0.9f};
static const float kEllipsoidSpeed = 0.6f;

static int failures = 0;

static void fail(const char* what, unsigned seq) {
  if (failures++ < 10) fprintf(stderr, "cyclone_sub: FAIL %s (seq %u)\n", what, seq);
}

static int near(double a, double b, double tol) { return fabs(a - b) <= tol; }

static int header_ok(const dynavoid_msg_Header* h) {
  return h->stamp.sec >= 0 && h->stamp.nanosec < 1000000000u && h->frame_id && strcmp(h->frame_id, "E") == 0;
}

static unsigned last_state_seq = 0;
static int have_state_seq = 0;
static double state_x_min = 1e9, state_x_max = -1e9;

static void check_state(const dynavoid_msg_VehicleState* s) {
  const unsigned seq = s->header.seq;
  if (!header_ok(&s->header)) fail("vehicle_state header (stamp or frame_id \"E\")", seq);
  if (have_state_seq && seq <= last_state_seq) fail("vehicle_state seq not increasing", seq);
  last_state_seq = seq;
  have_state_seq = 1;
  const double* p = s->position;
  /* The mission flies from (0, 0, 1.2) to (7, 0, 1.2) past obstacles 1.8 m aside. */
  if (!(p[0] > -1.0 && p[0] < 8.0 && fabs(p[1]) < 2.5 && p[2] > 0.2 && p[2] < 2.5))
    fail("vehicle_state position outside the smoke flight volume", seq);
  const double v = sqrt(s->velocity[0] * s->velocity[0] + s->velocity[1] * s->velocity[1] +
                        s->velocity[2] * s->velocity[2]);
  /* v_max 4 m/s (config/planner.yaml), the primitive's 5 % speed margin and tracking overshoot. */
  if (!(v < 4.5)) fail("vehicle_state speed above v_max", seq);
  const double* q = s->orientation;
  if (!near(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-6))
    fail("vehicle_state orientation not a unit quaternion", seq);
  for (int i = 0; i < 3; ++i)
    if (!isfinite(s->angular_velocity[i]) || fabs(s->angular_velocity[i]) > 20.0)
      fail("vehicle_state angular_velocity", seq);
  if (p[0] < state_x_min) state_x_min = p[0];
  if (p[0] > state_x_max) state_x_max = p[0];
}

static int boxes_seen = 0, ellipsoids_seen = 0;

static void check_obstacles(const dynavoid_msg_ObstacleArray* m) {
  const unsigned seq = m->header.seq, n = m->count;
  if (!header_ok(&m->header)) fail("obstacles header", seq);
  if (n > 2) fail("obstacles: more than the scenario's 2", seq);
  if (m->id._length != n || m->classification._length != n || m->from_static_map._length != n ||
      m->position._length != 3 * n || m->velocity._length != 3 * n || m->aabb_min._length != 3 * n ||
      m->aabb_max._length != 3 * n || m->track_point._length != 3 * n || m->point_count._length != n ||
      m->covariance._length != 36 * n) {
    fail("obstacles: sequence lengths do not match count", seq);
    return;
  }
  if (!isnan(m->t_gap) || m->compute_ms != 0.0) fail("obstacles: oracle t_gap NaN and compute_ms 0", seq);
  for (unsigned i = 0; i < n; ++i) {
    const float* p = m->position._buffer + 3 * i;
    const float* v = m->velocity._buffer + 3 * i;
    const float* lo = m->aabb_min._buffer + 3 * i;
    const float* hi = m->aabb_max._buffer + 3 * i;
    if (m->classification._buffer[i] == dynavoid_msg_ObstacleClass_STATIC) {
      for (int k = 0; k < 3; ++k) {
        if (!near(p[k], kBoxCenter[k], 1e-4) || !near(lo[k], kBoxCenter[k] - kBoxHalf[k], 1e-4) ||
            !near(hi[k], kBoxCenter[k] + kBoxHalf[k], 1e-4) || v[k] != 0.0f)
          fail("obstacles: the static box is not where smoke.yaml puts it", seq);
      }
      ++boxes_seen;
    } else if (m->classification._buffer[i] == dynavoid_msg_ObstacleClass_DYNAMIC) {
      const double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (!near(p[0], kEllipsoidX, 1e-4) || !near(p[2], kEllipsoidZ, 1e-4) ||
          fabs(p[1]) > kEllipsoidHalfY + 1e-3 || !near(speed, kEllipsoidSpeed, 0.01) ||
          !near(v[0], 0.0, 1e-4) || !near(v[2], 0.0, 1e-4))
        fail("obstacles: the ellipsoid is off its reciprocating path", seq);
      for (int k = 0; k < 3; ++k)
        if (!near(hi[k] - lo[k], 2 * kEllipsoidHalf[k], 1e-3)) fail("obstacles: ellipsoid box size", seq);
      ++ellipsoids_seen;
    } else {
      fail("obstacles: oracle class neither STATIC nor DYNAMIC", seq);
    }
    if (m->id._buffer[i] == 0) fail("obstacles: oracle id 0", seq);
  }
}

int main(int argc, char** argv) {
  if (argc != 6) {
    fprintf(stderr, "usage: cyclone_sub DOMAIN TIMEOUT_S MIN_STATES MIN_OBSTACLE_SETS MIN_X\n");
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const double timeout_s = atof(argv[2]);
  const int min_states = atoi(argv[3]), min_sets = atoi(argv[4]);
  const double min_x = atof(argv[5]);

  const dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "cyclone_sub: dds_create_participant: %s\n", dds_strretcode(-pp));
    return 1;
  }
  const dds_entity_t t_state = dds_create_topic(pp, &dynavoid_msg_VehicleState_desc, "dynavoid/vehicle_state", NULL, NULL);
  const dds_entity_t t_obs = dds_create_topic(pp, &dynavoid_msg_ObstacleArray_desc, "dynavoid/obstacles", NULL, NULL);
  if (t_state < 0 || t_obs < 0) {
    fprintf(stderr, "cyclone_sub: dds_create_topic: %s\n", dds_strretcode(-(t_state < 0 ? t_state : t_obs)));
    return 1;
  }
  /* Best effort readers match both the state writer (best effort) and the obstacle
   * writer (reliable). */
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, MAX_SAMPLES);
  const dds_entity_t r_state = dds_create_reader(pp, t_state, qos, NULL);
  const dds_entity_t r_obs = dds_create_reader(pp, t_obs, qos, NULL);
  dds_delete_qos(qos);
  if (r_state < 0 || r_obs < 0) {
    fprintf(stderr, "cyclone_sub: dds_create_reader failed\n");
    return 1;
  }

  void* samples[MAX_SAMPLES];
  dds_sample_info_t infos[MAX_SAMPLES];
  int states = 0, sets = 0, empty_sets = 0;
  const dds_time_t end = dds_time() + (dds_time_t)(timeout_s * 1e9);
  while (dds_time() < end && (states < min_states || sets < min_sets || state_x_max < min_x)) {
    memset(samples, 0, sizeof samples);
    int n = dds_take(r_state, samples, infos, MAX_SAMPLES, MAX_SAMPLES);
    for (int i = 0; i < n; ++i)
      if (infos[i].valid_data) {
        check_state((const dynavoid_msg_VehicleState*)samples[i]);
        ++states;
      }
    if (n > 0) dds_return_loan(r_state, samples, n);
    memset(samples, 0, sizeof samples);
    n = dds_take(r_obs, samples, infos, MAX_SAMPLES, MAX_SAMPLES);
    for (int i = 0; i < n; ++i)
      if (infos[i].valid_data) {
        const dynavoid_msg_ObstacleArray* m = (const dynavoid_msg_ObstacleArray*)samples[i];
        check_obstacles(m);
        if (m->count > 0) ++sets;
        else ++empty_sets;
      }
    if (n > 0) dds_return_loan(r_obs, samples, n);
    dds_sleepfor(DDS_MSECS(5));
  }
  dds_delete(pp);
  printf("cyclone_sub: vehicle_state %d samples (x %.2f .. %.2f m); obstacles %d sets "
         "(%d empty), static box seen %d times, ellipsoid %d times; %d failed checks\n",
         states, state_x_min, state_x_max, sets, empty_sets, boxes_seen, ellipsoids_seen, failures);
  if (failures > 0) return 1;
  if (states < min_states || sets < min_sets || state_x_max < min_x) {
    fprintf(stderr, "cyclone_sub: FAIL %d/%d vehicle states, %d/%d obstacle sets, x reached %.2f/%.2f m in %.0f s\n",
            states, min_states, sets, min_sets, state_x_max, min_x, timeout_s);
    return 1;
  }
  if (boxes_seen == 0 || ellipsoids_seen == 0) {
    fprintf(stderr, "cyclone_sub: FAIL did not see both of smoke.yaml's obstacles\n");
    return 1;
  }
  return 0;
}
