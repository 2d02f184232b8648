/* The C ABI of a contact law compiled outside this project (a plug-in, docs/add-a-contact-law.md).
 * A plug-in is a shared library that exports
 *     const shearbox_law* shearbox_contact_law(void);
 * returning a pointer valid until the process ends. Units are SI; conventions as in
 * model/contact/contact_law.hpp: n points from body i to body j, vrel is the velocity of i's contact
 * point relative to j's (vn = vrel . n > 0 approaching), the normal force is positive when repulsive,
 * and the tangential force acts on body i (body j receives the opposite). Plain C, no project headers. */
#ifndef SHEARBOX_LAW_ABI_H
#define SHEARBOX_LAW_ABI_H

/* 2: rolling resistance (mu_r, the relative spin, the rolling moment) and the stored energy. */
#define SHEARBOX_LAW_ABI_VERSION 2

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double Estar, Gstar; /* effective Young's and shear moduli [Pa] */
  double beta;         /* EDEM damping ratio ln e / sqrt(ln^2 e + pi^2) (<= 0) */
  double mu;           /* Coulomb friction coefficient */
  double restitution;  /* the coefficient of restitution e that beta came from */
  double mu_r;         /* rolling-resistance coefficient (0 = none) */
} shearbox_pair_params;

typedef struct {
  double overlap;         /* R_i + R_j - |x_j - x_i| [m], > 0 in contact */
  double n[3];            /* unit normal from i to j */
  double vrel[3];         /* contact-point velocity of i relative to j, half-step [m/s] */
  double vrel_damping[3]; /* the same from the predicted end-of-step velocities, for damping [m/s] */
  double wrel_damping[3]; /* spin of i minus spin of j (a wall's spin is 0), predicted end-of-step [rad/s] */
  double Rstar, mstar;    /* effective radius [m] and mass [kg] */
  double dt;              /* time step [s] */
} shearbox_contact_state;

typedef struct {
  double tangential[3]; /* the law's per-contact memory, zero at first touch */
} shearbox_history;

typedef struct {
  double normal;        /* along -n on body i, > 0 repulsive [N] */
  double tangential[3]; /* on body i [N] */
  double rolling[3];    /* a moment on body i besides the tangential force's (j receives the opposite) [N m] */
} shearbox_force;

/* Which closed form the law-specific catalogue cases hold the law to (model/contact/contact_law.hpp). */
enum { SHEARBOX_TOTAL_DISPLACEMENT = 0, SHEARBOX_INCREMENTAL_FORCE = 1 };

typedef struct {
  int abi_version;         /* SHEARBOX_LAW_ABI_VERSION */
  const char* name;        /* shown in reports; letters, digits and '_' */
  const char* description;
  int tangential_spring;   /* SHEARBOX_TOTAL_DISPLACEMENT or SHEARBOX_INCREMENTAL_FORCE */
  /* One contact, one step: reads p and s, updates h, writes f. clip_tensile != 0: clip a negative total
   * normal force at zero (the catalogue's clipped-damping cases ask for it). */
  void (*evaluate)(const shearbox_pair_params* p, const shearbox_contact_state* s, shearbox_history* h,
                   int clip_tensile, shearbox_force* f);
  /* Elastic energy the contact stores (normal and tangential springs) [J], for the energy audit; reads
   * s->overlap and s->Rstar only. */
  double (*stored_energy)(const shearbox_pair_params* p, const shearbox_contact_state* s, const shearbox_history* h);
} shearbox_law;

typedef const shearbox_law* (*shearbox_contact_law_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* SHEARBOX_LAW_ABI_H */
