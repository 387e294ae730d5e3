/* excavator.c - an excavator's front: boom, arm and bucket, a planar chain of rigid links on
 * revolute joints, each link turned by a cylinder pinned to it and to the link before it
 * (the boom's to the machine). The cylinders' extensions x_i are the coordinates.
 *
 * Kinematics. Link i's frame has its origin at its joint P_i and its x axis towards the
 * next joint (the bucket's: its tip), at the absolute angle th_i = phi_0 + ... + phi_i above
 * the machine's forward axis; P_0 is the boom's foot pin, P_{i+1} = P_i + L_i (cos th_i,
 * sin th_i). Cylinder i's pins lie at radii r_a (on the link before) and r_b (on link i)
 * from P_i, at polar angles a_a and a_b in their links' frames; its pin-to-pin length s_i =
 * s_0,i + x_i gives the joint angle phi_i = psi_i - a_b + a_a, s^2 = r_a^2 + r_b^2 -
 * 2 r_a r_b cos psi (ddh_pin_joint, with the sense in which extending turns the link), and
 * phi_i' = d phi_i/d x_i, phi_i''. A bucket on a four-bar linkage (the usual one: a rocker
 * pinned to the arm at A, a coupler pinned to the bucket at P, the cylinder's rod on their
 * joint M) takes two triangles: C A M (C the cylinder's base pin, |CM| = s) gives the
 * rocker's angle and M(s); B M P (B the bucket's joint) the angle of P about B from the
 * side |BM| = d(s); phi' and phi'' follow by the chain rule.
 *
 * Dynamics (Kane's method with the joint rates as generalized speeds). A point Q of link i
 * moves with dQ/dt = sum_{k<=i} phi_k' perp(Q - P_k): its partial velocities are
 * J_k = perp(Q - P_k), and its acceleration at zero joint accelerations is a_v =
 * -sum_{k<i} L_k w_k^2 u(th_k) - w_i^2 (Q - P_i), w_k = d th_k/dt. With every body (the links
 * at their centres of gravity, the payload in the bucket):
 *   M_phi = sum m J^T J + sum_i I_i e_i e_i^T,  h = sum m J^T a_v,
 *   tau = sum J^T (0, -m g) + J_tip^T F_dig,
 * and in the extensions (phi' = D v, D = diag(phi_i'), phi'' = D a + D2 v^2):
 *   (D M_phi D + diag(m_piston)) a = F_rod + D (tau - h - M_phi D2 v^2),
 * F_rod the cylinders' net rod forces (their oil, seals and end stops: w->fa). The front
 * solves this 3 x 3 system in its post pass, after its cylinders' evaluations, and sets
 * their accelerations. Its stored energy is the links' and the payload's kinetic and
 * potential energy (the pistons' kinetic energy is their cylinders'); the soil's force on
 * the tip does the boundary work digging_work.
 *
 * On a swing (a swing component naming it as its front) the chain lies in the vertical plane
 * through the swing axis, its boom foot pin at front_radius R forward of the axis. Its
 * inertia about that axis is J_f = sum m (R + x)^2 + sum_i I_i cos^2 th_i (x a body's
 * distance forward of the foot pin; each link a lamina in that plane, slender along its
 * axis), with G_j = dJ_f/dphi_j. The kinetic energy gains (J_0 + J_f) W^2 / 2 at swing speed
 * W, so Lagrange's equations add (Kane's, in these coordinates, the same)
 *   swing:  d/dt ((J_0 + J_f) W) = T      (swing.c: J_f on its node, and -dJ_f/dt W),
 *   front:  tau_j += W^2 G_j / 2         (swinging pulls the front outwards).
 * The front gives J_f and dJ_f/dt to its swing (ddh_excavator_swing); of the power
 * (dJ_f/dt) W^2 that the swing's torque gives up, half is the work the front receives (in
 * its stored energy). See docs/components/excavator.md. */
#include "internal.h"

#include <string.h>

#define S ddh_excavator
#define LP(i, f) offsetof(S, l[i].f)
#define PR(o, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, o, si, sh, d, lo, hi, fl, doc}
/* one link's keys: its name, what its base pin is on, the default turning sense */
#define LINK(i, nm, before, turn_def)                                                         \
  {nm "_cylinder", P_COMP, LP(i, cyl), "", "", NAN, 0, 0, PF_REQ,                              \
   "the cylinder that turns the " nm " (its load: this component)"},                           \
      PR(LP(i, length), nm "_length", "m", "m", NAN, 0, 100, PF_REQ | PF_LOX,                  \
         "from the " nm "'s joint to the next joint (the bucket: to its tip)"),                   \
      PR(LP(i, mass), nm "_mass", "kg", "kg", NAN, 0, 1e6, PF_REQ, "the " nm "'s mass"),      \
      PR(LP(i, cg_x), nm "_cg_x", "m", "m", NAN, -100, 100, PF_OPT,                            \
         "its centre of gravity along it, from its joint (default: half its length)"),         \
      PR(LP(i, cg_y), nm "_cg_y", "m", "m", 0, -100, 100, 0,                                   \
         "its centre of gravity across it (counter-clockwise of its axis)"),                   \
      PR(LP(i, inertia), nm "_inertia", "kg.m2", "kg.m2", NAN, 0, 1e7, PF_OPT,                 \
         "its moment of inertia about its centre of gravity (default: slender rod m L^2/12)"), \
      PR(LP(i, base_x), nm "_base_x", "m", "m", NAN, -100, 100, PF_REQ,                        \
         "the " nm " cylinder's base pin along " before),                                     \
      PR(LP(i, base_y), nm "_base_y", "m", "m", NAN, -100, 100, PF_REQ,                        \
         "the " nm " cylinder's base pin across " before),                                    \
      PR(LP(i, rod_x), nm "_rod_x", "m", "m", NAN, -100, 100, PF_REQ,                          \
         "the " nm " cylinder's rod pin along the " nm ", from its joint"),                    \
      PR(LP(i, rod_y), nm "_rod_y", "m", "m", 0, -100, 100, 0,                                 \
         "the " nm " cylinder's rod pin across the " nm),                                      \
      PR(LP(i, retracted_length), nm "_retracted_length", "m", "m", NAN, 0, 100,               \
         PF_REQ | PF_LOX, "the " nm " cylinder's pin-to-pin length at zero extension"),        \
  {                                                                                            \
    nm "_turn", P_CHOICE, LP(i, turn), "", "ccw|cw", turn_def, 0, 0, 0,                        \
        "which way extending the cylinder turns the " nm ", seen with the machine facing "     \
        "right (ccw: up)"                                                                      \
  }
static const ddh_param params[] = {
    LINK(DDH_EXC_BOOM, "boom", "the machine's forward axis from the boom's foot pin", 0),
    LINK(DDH_EXC_ARM, "arm", "the boom, from the boom's foot pin", 1),
    LINK(DDH_EXC_BUCKET, "bucket", "the arm, from the arm's joint", 1),
    PR(offsetof(S, fb.rocker_x), "bucket_rocker_x", "m", "m", NAN, -100, 100, PF_OPT,
       "a four-bar linkage: the rocker's pin on the arm, along it from the arm's joint "
       "(default: no linkage, the bucket cylinder's rod pinned to the bucket)"),
    PR(offsetof(S, fb.rocker_y), "bucket_rocker_y", "m", "m", 0, -100, 100, 0,
       "the rocker's pin on the arm, across it"),
    PR(offsetof(S, fb.rocker), "bucket_rocker_length", "m", "m", NAN, 0, 100, PF_OPT | PF_LOX,
       "the rocker's pin to the joint of rocker, coupler and the cylinder's rod"),
    PR(offsetof(S, fb.coupler), "bucket_coupler_length", "m", "m", NAN, 0, 100,
       PF_OPT | PF_LOX, "that joint to the coupler's pin on the bucket (bucket_rod_x, _y)"),
    {"bucket_rocker_side", P_CHOICE, offsetof(S, fb.rocker_side), "", "ccw|cw", 1, 0, 0, 0,
     "the side of the line from the rocker's pin to the cylinder's base pin where the "
     "rocker's joint lies (cw: clockwise of it)"},
    {"bucket_coupler_side", P_CHOICE, offsetof(S, fb.coupler_side), "", "ccw|cw", 1, 0, 0, 0,
     "the side of the line from the bucket's joint to the rocker's joint where the "
     "coupler's pin lies"},
    PR(offsetof(S, payload), "payload", "kg", "kg", 0, 0, 1e6, 0, "the mass in the bucket"),
    PR(offsetof(S, payload_x), "payload_x", "m", "m", NAN, -100, 100, PF_OPT,
       "its centre of gravity along the bucket (default: the bucket's)"),
    PR(offsetof(S, payload_y), "payload_y", "m", "m", NAN, -100, 100, PF_OPT,
       "its centre of gravity across the bucket (default: the bucket's)"),
    {"dig_force", P_CURVE, offsetof(S, dig), "s|N", "s|N", NAN, -1e8, 1e8, 0,
     "the soil's force on the bucket tip against time (default: none)"},
    PR(offsetof(S, dig_angle), "dig_angle", "rad", "deg", 0, -2 * DDH_PI, 2 * DDH_PI, PF_ANGLE,
       "the direction of that force, counter-clockwise from the forward axis (0: it pushes "
       "the tip away from the machine)"),
};
#undef LINK
#undef PR
#undef LP

static const ddh_chan chans[] = {
    {"boom_angle", "rad", "the boom above the forward axis"},
    {"arm_angle", "rad", "the arm's joint angle, from the boom's axis"},
    {"bucket_angle", "rad", "the bucket's joint angle, from the arm's axis"},
    {"boom_cylinder_length", "m", "the boom cylinder's pin-to-pin length"},
    {"arm_cylinder_length", "m", "the arm cylinder's pin-to-pin length"},
    {"bucket_cylinder_length", "m", "the bucket cylinder's pin-to-pin length"},
    {"boom_load_force", "N",
     "the static force of the front on the boom cylinder, against extension"},
    {"arm_load_force", "N", "the static force on the arm cylinder, against extension"},
    {"bucket_load_force", "N", "the static force on the bucket cylinder, against extension"},
    {"tip_x", "m", "the bucket tip, forward of the boom's foot pin"},
    {"tip_y", "m", "the bucket tip, above the boom's foot pin"},
    {"dig_force", "N", "the soil's force on the tip"},
};
static const ddh_equant quants[] = {
    {"digging_work", EQ_BOUNDARY, "work done by the bucket tip against the soil's force", 0},
};

/* where everything is at the extensions x (the model's state) */
typedef struct pose {
  double phi[DDH_EXC_LINKS], d1[DDH_EXC_LINKS], d2[DDH_EXC_LINKS]; /* joint angles, d/dx */
  double s[DDH_EXC_LINKS];                 /* pin-to-pin lengths [m] */
  double th[DDH_EXC_LINKS];                /* absolute angles */
  double p[DDH_EXC_LINKS + 1][2];          /* the joints, then the tip */
  double cg[DDH_EXC_LINKS + 1][2];         /* the links' centres of gravity, the payload's */
  double v[DDH_EXC_LINKS];                 /* the cylinders' velocities */
} pose;

/* the bucket's angle from its linkage at cylinder length s, and its derivatives by s */
static void four_bar(const S *e, double s, double *phi, double *d1, double *d2) {
  const ddh_exc_fourbar *f = &e->fb;
  const ddh_exc_link *l = &e->l[DDH_EXC_BUCKET];
  double p1, q1, q2; /* the rocker's angle from the line to the base pin */
  ddh_pin_joint(f->ca, f->rocker, s, f->s1, &p1, &q1, &q2);
  double an = f->gamma + p1, u[2] = {cos(an), sin(an)}, n[2] = {-u[1], u[0]};
  /* M about the bucket's joint, and its derivatives by s */
  double mx = f->ax + f->rocker * u[0], my = f->ay + f->rocker * u[1];
  double m1[2] = {f->rocker * n[0] * q1, f->rocker * n[1] * q1};
  double m2[2] = {f->rocker * (n[0] * q2 - u[0] * q1 * q1),
                  f->rocker * (n[1] * q2 - u[1] * q1 * q1)};
  double d = hypot(mx, my);
  double dd1 = (mx * m1[0] + my * m1[1]) / d;
  double dd2 = (m1[0] * m1[0] + m1[1] * m1[1] + mx * m2[0] + my * m2[1] - dd1 * dd1) / d;
  double b0 = atan2(my, mx);
  double b1 = (mx * m1[1] - my * m1[0]) / (d * d);
  double b2 = (mx * m2[1] - my * m2[0]) / (d * d) - 2.0 * b1 * dd1 / d;
  /* the coupler's pin about the bucket's joint: its angle from BM, by the side |BM| = d */
  double rp = l->rb, lc = f->coupler, k2 = lc * lc - rp * rp;
  double c = (d * d - k2) / (2.0 * d * rp);
  double c1 = (1.0 + k2 / (d * d)) / (2.0 * rp), c2 = -k2 / (rp * d * d * d);
  c = c > 1 - 1e-12 ? 1 - 1e-12 : (c < -1 + 1e-12 ? -1 + 1e-12 : c);
  double sq = sqrt(1.0 - c * c);
  double w0 = f->s2 * acos(c), w1 = -f->s2 * c1 / sq;
  double w2 = -f->s2 * (c2 / sq + c1 * c1 * c / (sq * sq * sq));
  *phi = b0 + w0 - l->ab;
  *d1 = b1 + w1 * dd1;
  *d2 = b2 + w2 * dd1 * dd1 + w1 * dd2;
}

static void pose_of(const ddh_model *m, const S *e, const double *x, pose *k) {
  double th = 0.0;
  k->p[0][0] = k->p[0][1] = 0.0;
  for (int i = 0; i < DDH_EXC_LINKS; i++) {
    const ddh_exc_link *l = &e->l[i];
    const ddh_comp *cy = &m->comp[l->cyl];
    double psi;
    k->s[i] = l->retracted_length + x[cy->x + DDH_CYL_POSITION];
    k->v[i] = x[cy->x + DDH_CYL_VELOCITY];
    if (i == DDH_EXC_BUCKET && !isnan(e->fb.rocker_x)) {
      four_bar(e, k->s[i], &k->phi[i], &k->d1[i], &k->d2[i]);
    } else {
      ddh_pin_joint(l->ra, l->rb, k->s[i], l->sigma, &psi, &k->d1[i], &k->d2[i]);
      k->phi[i] = psi - l->ab + l->aa;
    }
    th += k->phi[i];
    k->th[i] = th;
    double c = cos(th), s = sin(th);
    k->p[i + 1][0] = k->p[i][0] + l->length * c;
    k->p[i + 1][1] = k->p[i][1] + l->length * s;
    k->cg[i][0] = k->p[i][0] + c * l->cg_x - s * l->cg_y;
    k->cg[i][1] = k->p[i][1] + s * l->cg_x + c * l->cg_y;
    if (i == DDH_EXC_BUCKET) {
      k->cg[i + 1][0] = k->p[i][0] + c * e->payload_x - s * e->payload_y;
      k->cg[i + 1][1] = k->p[i][1] + s * e->payload_x + c * e->payload_y;
    }
  }
}

/* the soil's force on the tip at t [N] */
static double dig_at(const ddh_model *m, const S *e, double t) {
  return e->dig >= 0 ? ddh_table_eval(&m->curves[e->dig], t) : 0.0;
}

/* the equations in the joint angles: M_phi, h (velocity terms), tau (gravity and the
 * soil), with the joint rates wr = phi' */
typedef struct dyn {
  double M[DDH_EXC_LINKS][DDH_EXC_LINKS], h[DDH_EXC_LINKS], tau[DDH_EXC_LINKS];
  double wr[DDH_EXC_LINKS], f[2]; /* joint rates; the soil's force */
  /* on a swing: the centrifugal torques W^2 G_j / 2, the inertia J_f about the swing axis
   * and its rate */
  double tc[DDH_EXC_LINKS], jf, jdot;
} dyn;

/* one body of mass mb at q on link i */
static void body(const ddh_model *m, const pose *k, const double w[], int i, double mb,
                 const double q[2], dyn *d) {
  if (mb == 0.0) {
    return;
  }
  double J[DDH_EXC_LINKS][2];
  double av[2] = {-w[i] * w[i] * (q[0] - k->p[i][0]), -w[i] * w[i] * (q[1] - k->p[i][1])};
  for (int j = 0; j < i; j++) {
    const double ln = w[j] * w[j];
    av[0] -= ln * (k->p[j + 1][0] - k->p[j][0]);
    av[1] -= ln * (k->p[j + 1][1] - k->p[j][1]);
  }
  for (int j = 0; j <= i; j++) {
    J[j][0] = -(q[1] - k->p[j][1]);
    J[j][1] = q[0] - k->p[j][0];
  }
  for (int j = 0; j <= i; j++) {
    for (int l = 0; l <= i; l++) {
      d->M[j][l] += mb * (J[j][0] * J[l][0] + J[j][1] * J[l][1]);
    }
    d->h[j] += mb * (J[j][0] * av[0] + J[j][1] * av[1]);
    d->tau[j] -= mb * m->env.gravity * J[j][1];
  }
}

static void dynamics(const ddh_model *m, const S *e, const pose *k, double t, dyn *d) {
  memset(d, 0, sizeof *d);
  double w[DDH_EXC_LINKS], acc = 0.0;
  for (int i = 0; i < DDH_EXC_LINKS; i++) {
    d->wr[i] = k->d1[i] * k->v[i];
    acc += d->wr[i];
    w[i] = acc;
  }
  for (int i = 0; i < DDH_EXC_LINKS; i++) {
    body(m, k, w, i, e->l[i].mass, k->cg[i], d);
    for (int j = 0; j <= i; j++) {
      for (int l = 0; l <= i; l++) {
        d->M[j][l] += e->l[i].inertia;
      }
    }
  }
  body(m, k, w, DDH_EXC_BUCKET, e->payload, k->cg[DDH_EXC_LINKS], d);
  double f = dig_at(m, e, t);
  d->f[0] = f * cos(e->dig_angle);
  d->f[1] = f * sin(e->dig_angle);
  const double *tip = k->p[DDH_EXC_LINKS];
  for (int j = 0; j < DDH_EXC_LINKS; j++) {
    d->tau[j] += -d->f[0] * (tip[1] - k->p[j][1]) + d->f[1] * (tip[0] - k->p[j][0]);
  }
}

/* on a swing turning at W (rad/s, forward radius R of the foot pin): J_f, its rate and the
 * centrifugal torques (all 0 without one) */
static void swing_terms(const S *e, const pose *k, double R, double W, dyn *d) {
  double g[DDH_EXC_LINKS] = {0.0, 0.0, 0.0}, jf = 0.0;
  for (int i = 0; i <= DDH_EXC_LINKS; i++) { /* the links, then the payload on the bucket */
    const int li = i < DDH_EXC_LINKS ? i : DDH_EXC_BUCKET;
    const double mb = i < DDH_EXC_LINKS ? e->l[i].mass : e->payload, *q = k->cg[i];
    const double r = R + q[0];
    jf += mb * r * r;
    for (int j = 0; j <= li; j++) {
      g[j] -= 2.0 * mb * r * (q[1] - k->p[j][1]); /* dx/dphi_j = -(y - y_j) */
    }
    if (i < DDH_EXC_LINKS) {
      const double c = cos(k->th[i]), s = sin(k->th[i]);
      jf += e->l[i].inertia * c * c;
      for (int j = 0; j <= i; j++) {
        g[j] -= 2.0 * e->l[i].inertia * s * c;
      }
    }
  }
  d->jf = jf;
  d->jdot = 0.0;
  for (int j = 0; j < DDH_EXC_LINKS; j++) {
    d->jdot += g[j] * d->wr[j];
    d->tc[j] = 0.5 * W * W * g[j];
  }
}

/* the tip's velocity dotted with the soil's force: the power the soil takes is its negative */
static double soil_power(const pose *k, const dyn *d) {
  const double *tip = k->p[DDH_EXC_LINKS];
  double vt[2] = {0.0, 0.0};
  for (int j = 0; j < DDH_EXC_LINKS; j++) {
    vt[0] -= d->wr[j] * (tip[1] - k->p[j][1]);
    vt[1] += d->wr[j] * (tip[0] - k->p[j][0]);
  }
  return -(d->f[0] * vt[0] + d->f[1] * vt[1]);
}

/* carried by its three cylinders (setup checks which is which) */
static int *carrier(ddh_comp *l, const ddh_comp *by) {
  S *e = &l->u.exc;
  if (!by) {
    e->ncarried = 0;
    e->swing = -1;
    for (int i = 0; i < DDH_EXC_LINKS; i++) {
      e->carried[i] = -1;
    }
    return NULL;
  }
  if (by->type == &ddh_type_swing) {
    return &e->swing; /* the upper structure it stands on */
  }
  return by->type == &ddh_type_cylinder && e->ncarried < DDH_EXC_LINKS
             ? &e->carried[e->ncarried++]
             : NULL;
}

static const char *const link_name[DDH_EXC_LINKS] = {"boom", "arm", "bucket"};

/* the linkage's constants, and that both its triangles close over the whole stroke (the
 * base pin at bx, bucket_base_y about the bucket's joint) */
static ddh_status four_bar_setup(const ddh_model *m, ddh_comp *c, double bx, ddh_error *err) {
  S *e = &c->u.exc;
  ddh_exc_fourbar *f = &e->fb;
  const ddh_exc_link *l = &e->l[DDH_EXC_BUCKET];
  if (!(l->rb > 0.0)) {
    return ddh_fail(err, DDH_ERR_RANGE, "%s:%d: %s: the coupler's pin sits on the bucket's joint",
                    c->file, c->line, c->name);
  }
  if (isnan(f->rocker) || isnan(f->coupler)) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s:%d: %s: a four-bar linkage (bucket_rocker_x given) needs "
                    "bucket_rocker_length and bucket_coupler_length",
                    c->file, c->line, c->name);
  }
  f->ax = f->rocker_x - e->l[DDH_EXC_ARM].length;
  f->ay = f->rocker_y;
  f->ca = hypot(bx - f->ax, l->base_y - f->ay);
  f->gamma = atan2(l->base_y - f->ay, bx - f->ax);
  f->s1 = f->rocker_side == 0 ? 1.0 : -1.0;
  f->s2 = f->coupler_side == 0 ? 1.0 : -1.0;
  const double stroke = m->comp[l->cyl].u.cylinder.stroke;
  for (int j = 0; j <= 64; j++) {
    double s = l->retracted_length + stroke * j / 64.0;
    if (!(s > fabs(f->ca - f->rocker) && s < f->ca + f->rocker)) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s:%d: %s: the bucket cylinder's pin-to-pin length %.4g m does not reach "
                      "the rocker: it must lie strictly inside (%.4g, %.4g) m over the stroke",
                      c->file, c->line, c->name, s, fabs(f->ca - f->rocker), f->ca + f->rocker);
    }
    double psi, q1, q2;
    ddh_pin_joint(f->ca, f->rocker, s, f->s1, &psi, &q1, &q2);
    double d = hypot(f->ax + f->rocker * cos(f->gamma + psi),
                     f->ay + f->rocker * sin(f->gamma + psi));
    if (!(d > fabs(l->rb - f->coupler) && d < l->rb + f->coupler)) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s:%d: %s: at a bucket cylinder length of %.4g m the coupler (%.4g m) "
                      "cannot join the rocker's joint, %.4g m from the bucket's joint, to the "
                      "bucket's pin, %.4g m from it",
                      c->file, c->line, c->name, s, f->coupler, d, l->rb);
    }
  }
  return DDH_OK;
}

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  S *e = &c->u.exc;
  const int self = (int)(c - m->comp);
  for (int i = 0; i < DDH_EXC_LINKS; i++) {
    ddh_exc_link *l = &e->l[i];
    const ddh_comp *cy = &m->comp[l->cyl];
    if (!(cy->type->roles & DDH_ROLE_CYLINDER) || cy->u.cylinder.load != self) {
      return ddh_fail(err, DDH_ERR_NETLIST,
                      "%s:%d: %s.%s_cylinder: \"%s\" must be a cylinder whose load is \"%s\"",
                      c->file, c->line, c->name, link_name[i], cy->name, c->name);
    }
    for (int j = 0; j < i; j++) {
      if (e->l[j].cyl == l->cyl) {
        return ddh_fail(err, DDH_ERR_NETLIST,
                        "%s:%d: %s: the %s and the %s name the same cylinder \"%s\"", c->file,
                        c->line, c->name, link_name[j], link_name[i], cy->name);
      }
    }
    if (isnan(l->cg_x)) {
      l->cg_x = 0.5 * l->length;
    }
    if (isnan(l->inertia)) {
      l->inertia = l->mass * l->length * l->length / 12.0;
    }
    /* the base pin about this link's joint, in the frame of the link before */
    double bx = l->base_x - (i > 0 ? e->l[i - 1].length : 0.0);
    l->ra = hypot(bx, l->base_y);
    l->aa = atan2(l->base_y, bx);
    l->rb = hypot(l->rod_x, l->rod_y);
    l->ab = atan2(l->rod_y, l->rod_x);
    l->sigma = l->turn == 0 ? 1.0 : -1.0;
    l->mp = cy->u.cylinder.piston_mass;
    if (i == DDH_EXC_BUCKET && !isnan(e->fb.rocker_x)) {
      ddh_status st = four_bar_setup(m, c, bx, err);
      if (st) {
        return st;
      }
      continue;
    }
    if (!(l->ra > 0.0) || !(l->rb > 0.0)) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s:%d: %s: the %s cylinder's %s pin sits on the %s's joint", c->file,
                      c->line, c->name, link_name[i], l->ra > 0.0 ? "rod" : "base",
                      link_name[i]);
    }
    double smin = fabs(l->ra - l->rb), smax = l->ra + l->rb;
    double s0 = l->retracted_length, s1 = s0 + cy->u.cylinder.stroke;
    if (s0 <= smin || s1 >= smax) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s:%d: %s: the %s cylinder's pin-to-pin length %.4g..%.4g m over its "
                      "stroke must lie strictly inside (%.4g, %.4g) m that its pins allow",
                      c->file, c->line, c->name, link_name[i], s0, s1, smin, smax);
    }
  }
  if (e->ncarried != DDH_EXC_LINKS) {
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s:%d: %s: %d cylinders name it as their load; an excavator's front has "
                    "three (boom, arm, bucket)",
                    c->file, c->line, c->name, e->ncarried);
  }
  if (isnan(e->payload_x)) {
    e->payload_x = e->l[DDH_EXC_BUCKET].cg_x;
  }
  if (isnan(e->payload_y)) {
    e->payload_y = e->l[DDH_EXC_BUCKET].cg_y;
  }
  return DDH_OK;
}

/* the static forces on the cylinders (lf: the initial equilibrium, sizing), the power the
 * soil takes; the pose for the post pass */
static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)dx;
  const S *e = &c->u.exc;
  pose k;
  dyn d;
  pose_of(m, e, x, &k);
  dynamics(m, e, &k, t, &d);
  w->lm[c - m->comp] = w->ldm[c - m->comp] = w->lf[c - m->comp] = 0.0;
  for (int i = 0; i < DDH_EXC_LINKS; i++) {
    w->lf[e->l[i].cyl] = -k.d1[i] * d.tau[i];
  }
  if (e->swing >= 0 && w->p) { /* (none in a static evaluation: ddh_load_force) */
    const ddh_swing *s = &m->comp[e->swing].u.swing;
    swing_terms(e, &k, s->front_radius, w->p[s->shaft], &d);
  }
  if (w->qd) {
    w->qd[c->q] = soil_power(&k, &d);
  }
  if (w->sc) {
    double *s = w->sc + c->s;
    memcpy(s, &d, sizeof d);
    memcpy(s + sizeof d / sizeof(double), &k, sizeof k);
  }
}

/* the cylinders' accelerations from their rod forces */
static void post(const ddh_model *m, const ddh_comp *c, const double *x, ddh_work *w) {
  (void)x;
  const S *e = &c->u.exc;
  const double *s = w->sc + c->s;
  dyn d;
  pose k;
  memcpy(&d, s, sizeof d);
  memcpy(&k, s + sizeof d / sizeof(double), sizeof k);
  enum { N = DDH_EXC_LINKS };
  double a[N][N], b[N];
  for (int i = 0; i < N; i++) {
    double md2 = 0.0;
    for (int j = 0; j < N; j++) {
      a[i][j] = k.d1[i] * d.M[i][j] * k.d1[j] + (i == j ? e->l[i].mp : 0.0);
      md2 += d.M[i][j] * k.d2[j] * k.v[j] * k.v[j];
    }
    b[i] = w->fa[e->l[i].cyl] + k.d1[i] * (d.tau[i] + d.tc[i] - d.h[i] - md2);
  }
  /* Cholesky: a is symmetric and positive definite (each piston has mass) */
  double l[N][N] = {{0}};
  for (int i = 0; i < N; i++) {
    for (int j = 0; j <= i; j++) {
      double sum = a[i][j];
      for (int q = 0; q < j; q++) {
        sum -= l[i][q] * l[j][q];
      }
      l[i][j] = i == j ? sqrt(sum) : sum / l[j][j];
    }
  }
  double y[N], acc[N];
  for (int i = 0; i < N; i++) {
    double sum = b[i];
    for (int q = 0; q < i; q++) {
      sum -= l[i][q] * y[q];
    }
    y[i] = sum / l[i][i];
  }
  for (int i = N - 1; i >= 0; i--) {
    double sum = y[i];
    for (int q = i + 1; q < N; q++) {
      sum -= l[q][i] * acc[q];
    }
    acc[i] = sum / l[i][i];
  }
  for (int i = 0; i < N; i++) {
    w->dx[m->comp[e->l[i].cyl].x + DDH_CYL_VELOCITY] = acc[i];
  }
}

static void out(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                double *y) {
  const S *e = &c->u.exc;
  pose k;
  dyn d;
  pose_of(m, e, x, &k);
  dynamics(m, e, &k, w->t, &d);
  for (int i = 0; i < DDH_EXC_LINKS; i++) {
    y[i] = k.phi[i];
    y[3 + i] = k.s[i];
    y[6 + i] = -k.d1[i] * d.tau[i];
  }
  y[9] = k.p[DDH_EXC_LINKS][0];
  y[10] = k.p[DDH_EXC_LINKS][1];
  y[11] = hypot(d.f[0], d.f[1]);
}

void ddh_excavator_swing(const ddh_comp *c, const ddh_work *w, double *jf, double *jdot) {
  *jf = *jdot = 0.0;
  if (c->u.exc.swing >= 0) { /* the two terms its evaluation left in its scratch's dyn */
    const char *s = (const char *)(w->sc + c->s);
    memcpy(jf, s + offsetof(dyn, jf), sizeof *jf);
    memcpy(jdot, s + offsetof(dyn, jdot), sizeof *jdot);
  }
}

/* the links' and the payload's kinetic and potential energy */
static double stored(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w) {
  const S *e = &c->u.exc;
  pose k;
  dyn d;
  pose_of(m, e, x, &k);
  dynamics(m, e, &k, w->t, &d);
  double kin = 0.0;
  for (int i = 0; i < DDH_EXC_LINKS; i++) {
    for (int j = 0; j < DDH_EXC_LINKS; j++) {
      kin += 0.5 * d.wr[i] * d.M[i][j] * d.wr[j];
    }
  }
  double pot = e->payload * k.cg[DDH_EXC_LINKS][1];
  for (int i = 0; i < DDH_EXC_LINKS; i++) {
    pot += e->l[i].mass * k.cg[i][1];
  }
  return kin + m->env.gravity * pot;
}

const ddh_ctype ddh_type_excavator = {
    .name = "excavator",
    .roles = DDH_ROLE_POTENTIAL | DDH_ROLE_LOAD | DDH_ROLE_MECHANISM,
    .summary = "an excavator's front: boom, arm and bucket turned by three cylinders",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 1, .q = quants,
    .ny = (int)(sizeof chans / sizeof chans[0]), .y = chans,
    .nscratch = (int)((sizeof(dyn) + sizeof(pose)) / sizeof(double)),
    .setup = setup, .eval = eval, .post = post, .out = out, .stored = stored,
    .carrier = carrier,
};
