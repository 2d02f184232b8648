#include "integrate/system.hpp"

#include "contact/contact_kernel.hpp"
#include "core/parallel.hpp"
#include "integrate/contact_pass.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <stdexcept>
#include <type_traits>

namespace dem {

namespace {
// The laws with SIMD contact kernels (contact/contact_kernel.hpp).
template <class Law>
constexpr bool has_contact_kernel = std::is_same_v<Law, HertzMindlinEDEM> || std::is_same_v<Law, HertzMindlinIncremental>;

// Adds the loads of items [begin, end) of a pair list (contacts or bonds; each the force on i and the
// torques on i and on j, at f[k - offset], ti[k - offset], tj[k - offset]) to their particles' f and t,
// item by item in order; items that do not touch (touching[k] == 0, if given) are skipped, as the zeros
// they would add change no sum. While consecutive items share their particle i, its sums stay in
// registers: the same additions in the same order, without a store and a load between two of them.
void add_pair_loads(Particles& p, const Pair* pairs, const std::uint8_t* touching, const Vec3* f, const Vec3* ti,
                    const Vec3* tj, std::size_t begin, std::size_t end, std::size_t offset = 0) {
  std::size_t k = begin;
  while (k < end) {
    const std::uint32_t i = pairs[k].i;
    Vec3 fi = p.f[i], tti = p.t[i];
    for (; k < end && pairs[k].i == i; ++k) {
      if (touching && !touching[k]) continue;
      const std::uint32_t j = pairs[k].j;
      fi += f[k - offset];
      tti += ti[k - offset];
      p.f[j] -= f[k - offset];
      p.t[j] += tj[k - offset];
    }
    p.f[i] = fi;
    p.t[i] = tti;
  }
}
}  // namespace


void System::initialise() {
  if (!(settings.dt > 0.0)) throw std::invalid_argument("settings.dt must be > 0");
  materials.finalise();
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (particles.material[i] < 0 || particles.material[i] >= materials.size())
      throw std::invalid_argument("particle " + std::to_string(i) + " names a material that does not exist");
  if (!settings.allow_large_dt && particles.size() > 0) {
    const double tr = rayleigh_time_step(*this);
    if (settings.dt > 0.2 * tr) {
      std::ostringstream o;
      o << "settings.dt = " << settings.dt << " s is above 0.2 x the Rayleigh time of the smallest particle ("
        << 0.2 * tr << " s); lower it";
      throw std::invalid_argument(o.str());
    }
  }
  if (settings.skin <= 0.0 && particles.size() > 0)
    settings.skin = 0.2 * *std::min_element(particles.radius.begin(), particles.radius.end());
  neighbours_.skin = settings.skin;
  if (walls.size() > max_walls)
    throw std::invalid_argument("a system may have at most " + std::to_string(max_walls) + " walls, not " +
                                std::to_string(walls.size()));
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (walls[w].material < 0 || walls[w].material >= materials.size())
      throw std::invalid_argument("wall '" + walls[w].name + "' names a material that does not exist");
  const std::size_t nw = walls.size() * particles.size();
  wall_history_.assign(nw, {});
  wall_f_.assign(nw, Vec3::Zero());
  wall_touching_.assign(nw, 0);
  if (bonds.incidence.start.size() != particles.size() + 1) bonds.incidence.build(bonds.pair, particles.size());
  // The energy audit starts again: particles added since the last initialise bring their own energy.
  wall_work_ = wall_work_abs_ = energy_ref_ = energy_scale_ = 0.0;
  energy_ref_set_ = false;
  initialised_ = true;
  evaluate_forces();
}

void System::particles_appended() {
  if (!initialised_) return initialise();
  const std::size_t nw = walls.size() * particles.size();
  wall_history_.resize(nw, {});
  wall_f_.resize(nw, Vec3::Zero());
  wall_touching_.resize(nw, 0);
  bonds.incidence.build(bonds.pair, particles.size());
  // The neighbour list sees the new size and is rebuilt in the next step's force evaluation.
}

void System::refresh_neighbours() {
  double wall_motion = 0.0;
  const bool walls_new = wall_origin_at_build_.size() != walls.size();
  for (std::size_t w = 0; w < walls.size() && !walls_new; ++w)
    wall_motion = std::max(wall_motion, (walls[w].origin - wall_origin_at_build_[w]).norm());
  if (!neighbours_.update(particles.x, particles.radius, walls_new, wall_motion)) return;
  const Particles& p = particles;
  // Wall candidates: every wall within radius + skin of the particle now, found per particle over the
  // threads (one bit per wall), then listed in particle and wall order.
  wall_cand_mask_.resize(p.size());
  for_each_index(p.size(), [&](std::size_t i) {
    std::uint32_t mask = 0;
    for (std::size_t w = 0; w < walls.size(); ++w) {
      WallTouch t;
      if (touch(walls[w], p.x[i], p.radius[i] + settings.skin, t)) mask |= std::uint32_t{1} << w;
    }
    wall_cand_mask_[i] = mask;
  });
  wall_cand_start_.assign(p.size() + 1, 0);
  wall_cand_.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t m = wall_cand_mask_[i]; m != 0; m &= m - 1)
      wall_cand_.push_back(static_cast<std::uint32_t>(std::countr_zero(m)));
    wall_cand_start_[i + 1] = static_cast<std::uint32_t>(wall_cand_.size());
  }
  index_wall_candidates();
  // Wall contacts are evaluated for candidates only; every other slot must hold no contact (it cannot
  // touch before the next rebuild), so clear any that a wall leaving the candidates left behind.
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::uint32_t e = wall_cand_start_[i];
    for (std::size_t w = 0; w < walls.size(); ++w) {
      if (e < wall_cand_start_[i + 1] && wall_cand_[e] == w) {
        ++e;
        continue;
      }
      const std::size_t slot = i * walls.size() + w;
      wall_history_[slot] = {};
      wall_touching_[slot] = 0;
      wall_f_[slot] = Vec3::Zero();
    }
  }
  wall_origin_at_build_.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) wall_origin_at_build_[w] = walls[w].origin;
  const auto& old_pairs = neighbours_.previous_pairs();
  // Carry each contact's history to its (i, j) key in the new, sorted list (a merge of two sorted lists).
  const auto& fresh = neighbours_.pairs();
  // The touching flags go with it: a pair not touching holds zeros (sphere_contacts relies on that).
  std::vector<ContactHistory> carried(fresh.size());
  std::vector<std::uint8_t> carried_touching(fresh.size(), 0);
  in_thread_blocks(fresh.size(), [&](std::size_t begin, std::size_t end) {
    if (begin == end) return;
    std::size_t a = std::lower_bound(old_pairs.begin(), old_pairs.end(), fresh[begin]) - old_pairs.begin();
    for (std::size_t b = begin; b < end; ++b) {
      while (a < old_pairs.size() && old_pairs[a] < fresh[b]) ++a;
      if (a < old_pairs.size() && old_pairs[a] == fresh[b]) {
        carried[b] = history_[a];
        carried_touching[b] = touching_[a];
      }
    }
  });
  history_ = std::move(carried);
  touching_ = std::move(carried_touching);
  pair_f_.clear();  // sized again where they are needed (sphere_contacts)
  pair_ti_.clear();
  pair_tj_.clear();
}

void System::index_wall_candidates() {
  const auto& st = wall_cand_start_;
  if (st.empty() && wall_cand_.empty()) return wall_cand_particle_.clear();  // not built yet
  if (st.empty() || st.front() != 0 || st.back() != wall_cand_.size() || !std::is_sorted(st.begin(), st.end()))
    throw std::runtime_error("wall candidates: the row starts do not index the " + std::to_string(wall_cand_.size()) +
                             " entries");
  wall_cand_particle_.resize(wall_cand_.size());
  for (std::size_t i = 0; i + 1 < wall_cand_start_.size(); ++i)
    std::fill(wall_cand_particle_.begin() + wall_cand_start_[i], wall_cand_particle_.begin() + wall_cand_start_[i + 1],
              static_cast<std::uint32_t>(i));
}

// The loads that do not come from contacts: gravity, the constant external loads, the background damping.
inline Vec3 System::base_force(std::size_t i) const {
  const Particles& p = particles;
  Vec3 f = p.mass[i] * settings.gravity + p.f_ext[i];
  if (settings.viscous_damping > 0.0) f -= settings.viscous_damping * p.mass[i] * p.v[i];
  return f;
}
inline Vec3 System::base_torque(std::size_t i) const {
  const Particles& p = particles;
  Vec3 t = p.t_ext[i];
  if (settings.viscous_damping > 0.0) t -= settings.viscous_damping / p.inv_inertia[i] * p.w[i];
  return t;
}

template <class Law>
void System::sphere_contacts(const Law& law) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(ContactHistory) == sizeof(Vec3) &&
                sizeof(Pair) == 2 * sizeof(std::uint32_t));
  const auto& pairs = neighbours_.pairs();
  const std::size_t np = pairs.size();
  Particles& p = particles;  // on one thread, f and t sum the loads of the pairs (evaluate_forces)
  // The loads go to arrays parallel to the pair list when the gather pass or keep_pair_loads needs them.
  // The pass writes the touching pairs' slots and clears those of contacts that just ended, so the slots
  // of pairs apart hold zeros (the gather relies on it) if they were zero when the pass started writing
  // them: after a rebuild, and after steps that did not write them.
  const bool full = keep_pair_loads || !one_pass_;
  if (full && (pair_f_.size() != np || !pair_slots_zero_apart_)) {
    pair_f_.resize(np);
    pair_ti_.resize(np);
    pair_tj_.resize(np);
    for_each_index(np, [&](std::size_t k) { pair_f_[k] = pair_ti_[k] = pair_tj_[k] = Vec3::Zero(); });
  }
  pair_slots_zero_apart_ = full;
  auto flat = [](auto* v) { return reinterpret_cast<double*>(v); };
  PairArrays a{reinterpret_cast<const std::uint32_t*>(pairs.data()), flat(p.x.data()), flat(p.v.data()),
               flat(p.w.data()), flat(v_pred_.data()), flat(w_pred_.data()), p.radius.data(), p.inv_mass.data(),
               p.material.data(), materials.pair_table(), static_cast<std::size_t>(materials.size()),
               reinterpret_cast<double*>(history_.data()), touching_.data(), flat(pair_f_.data()),
               flat(pair_ti_.data()), flat(pair_tj_.data()), settings.dt, law.tensile};
  // The Hertz-Mindlin laws on SIMD batches (contact/contact_kernel.hpp), any other law pair by pair; the
  // two give the same bits. No pair's result depends on another's.
  auto pass = [&](std::size_t begin, std::size_t end) {
    if constexpr (has_contact_kernel<Law>)
      default_contact_kernel(Law::spring).run(a, begin, end);
    else
      scalar_contact_pass(law, a, begin, end);
  };
  // Over threads: each takes one contiguous block of pairs, and the gather pass adds them up.
  if (!one_pass_) return in_thread_blocks(np, pass);
  // On one thread: block by block, each block's loads added to its particles while they are still in
  // cache, in pair order (see evaluate_forces); unless they are kept, into a scratch of one block.
  constexpr std::size_t block = 256;
  if (!full) {
    block_f_.resize(block);
    block_ti_.resize(block);
    block_tj_.resize(block);
    a.f = flat(block_f_.data());
    a.t_i = flat(block_ti_.data());
    a.t_j = flat(block_tj_.data());
  }
  const Vec3* f = full ? pair_f_.data() : block_f_.data();
  const Vec3* ti = full ? pair_ti_.data() : block_ti_.data();
  const Vec3* tj = full ? pair_tj_.data() : block_tj_.data();
  for (std::size_t b = 0; b < np; b += block) {
    const std::size_t e = std::min(np, b + block);
    a.out_begin = full ? 0 : b;
    pass(b, e);
    add_pair_loads(p, pairs.data(), touching_.data(), f, ti, tj, b, e, a.out_begin);
  }
}

template <class Law>
void System::wall_contacts(const Law& law) {
  // The geometry, particle by particle: which candidate walls touch (merged where two primitives see
  // one contact); the slots of the others are cleared.
  const std::size_t nw = walls.size();
  Particles& p = particles;
  wall_overlap_.resize(wall_cand_.size());  // scratch of this pass, per candidate entry
  wall_n_.resize(wall_cand_.size());
  wall_t_.resize(wall_cand_.size());
  const double merge_cos = std::cos(settings.wall_merge_angle_deg * pi / 180.0);
  for_each_index(p.size(), [&](std::size_t i) {
    // Per candidate entry e: hit[e - c0], and the touch's overlap and normal straight into the pass's
    // scratch (no per-wall array to initialise on every particle).
    const std::uint32_t c0 = wall_cand_start_[i], c1 = wall_cand_start_[i + 1];
    std::array<bool, max_walls> hit;  // entries c0..c1 - 1 are set before they are read
    for (std::uint32_t e = c0; e < c1; ++e) {
      WallTouch t;
      hit[e - c0] = touch(walls[wall_cand_[e]], p.x[i], p.radius[i], t);
      if (hit[e - c0]) {
        wall_overlap_[e] = t.overlap;
        wall_n_[e] = t.n;
      }
    }
    // One physical contact seen by two primitives (a sphere on the seam of a ring and its rim, or on
    // the edge shared by two walls) has two nearly parallel normals: keep only the deeper one (on a tie,
    // the wall listed first).
    if (merge_cos < 1.0)
      for (std::uint32_t e = c0; e < c1; ++e)
        for (std::uint32_t f = c0; f < c1 && hit[e - c0]; ++f)
          if (f != e && hit[f - c0] && wall_n_[f].dot(wall_n_[e]) > merge_cos &&
              (wall_overlap_[f] > wall_overlap_[e] || (wall_overlap_[f] == wall_overlap_[e] && f < e)))
            hit[e - c0] = false;
    // Only candidate walls can touch; the other slots stay empty (see refresh_neighbours). A slot not
    // touching holds no history and no force, so only a contact that just ended is cleared.
    for (std::uint32_t e = c0; e < c1; ++e) {
      const std::size_t slot = i * nw + wall_cand_[e];
      if (!hit[e - c0]) {
        if (wall_touching_[slot]) {
          wall_history_[slot] = {};
          wall_touching_[slot] = 0;
          wall_f_[slot] = Vec3::Zero();
        }
        continue;
      }
      wall_touching_[slot] = 1;
    }
  });

  // The law on the touches: the Hertz-Mindlin laws on SIMD batches (contact/contact_kernel.hpp), any
  // other law touch by touch; the same bits either way, on any thread count.
  // Listed over the candidate entries (in particle and candidate order), not over every particle.
  wall_touch_slot_.clear();
  wall_touch_entry_.clear();
  for (std::uint32_t e = 0; e < wall_cand_.size(); ++e) {
    const std::uint32_t slot = wall_cand_particle_[e] * static_cast<std::uint32_t>(nw) + wall_cand_[e];
    if (wall_touching_[slot]) {
      wall_touch_slot_.push_back(slot);
      wall_touch_entry_.push_back(e);
    }
  }
  wall_velocity_.resize(nw);
  wall_material_.resize(nw);
  for (std::size_t w = 0; w < nw; ++w) {
    wall_velocity_[w] = walls[w].velocity;
    wall_material_[w] = walls[w].material;
  }
  auto flat = [](auto& v) { return reinterpret_cast<decltype(v.data()->data())>(v.data()); };
  const WallTouchArrays a{wall_touch_slot_.data(), wall_touch_entry_.data(), nw, wall_overlap_.data(), flat(wall_n_), flat(p.v), flat(p.w),
                          flat(v_pred_), flat(w_pred_), p.radius.data(), p.mass.data(), p.material.data(),
                          flat(wall_velocity_), wall_material_.data(), materials.wall_pair_table(),
                          static_cast<std::size_t>(materials.size()), reinterpret_cast<double*>(wall_history_.data()),
                          flat(wall_f_), flat(wall_t_), settings.dt, law.tensile};
  const std::size_t nt = wall_touch_slot_.size();
  auto pass = [&](std::size_t begin, std::size_t end) {
    if constexpr (has_contact_kernel<Law>)
      default_contact_kernel(Law::spring).walls(a, begin, end);
    else
      scalar_wall_pass(law, a, begin, end);
  };
  in_thread_blocks(nt, pass);

  // Each particle adds the base loads to the sum of its pairs and bonds (evaluate_forces), then its
  // touches' loads in candidate order.
  for_each_index(p.size(), [&](std::size_t i) {
    if (one_pass_) {  // the gather pass has added them
      p.f[i] = base_force(i) + p.f[i];
      p.t[i] = base_torque(i) + p.t[i];
    }
    for (std::uint32_t e = wall_cand_start_[i]; e < wall_cand_start_[i + 1]; ++e) {
      const std::size_t slot = i * nw + wall_cand_[e];
      if (!wall_touching_[slot]) continue;
      p.f[i] += wall_f_[slot];
      p.t[i] += wall_t_[e];
    }
  });
}

void System::evaluate_forces() {
  if (!initialised_) throw std::logic_error("System::initialise() must be called before stepping");
  Particles& p = particles;
  const std::size_t n = p.size();
  refresh_neighbours();

  // Predicted end-of-step velocities from the loads of the previous evaluation (still in f, t).
  v_pred_.resize(n);
  w_pred_.resize(n);
  const double h = 0.5 * settings.dt;
  // Each particle sums the loads of its pairs, then of its bonds, in increasing order, and adds that sum
  // to the base loads. On one thread the contact pass adds each block of pairs to f and t as it
  // evaluates it, the bonds follow one by one, and the wall pass adds the base loads; over threads a
  // gather pass does it per particle. The same additions in the same order either way: the same bits on
  // any number of threads.
  one_pass_ = !parallel_worthwhile(n);
  for_each_index(n, [&](std::size_t i) {
    const bool free = p.motion[i] == Motion::free;
    v_pred_[i] = free ? Vec3(p.v[i] + h * p.inv_mass[i] * p.f[i]) : p.v[i];
    w_pred_[i] = free ? Vec3(p.w[i] + h * p.inv_inertia[i] * p.t[i]) : p.w[i];
    p.f[i] = p.t[i] = Vec3::Zero();
  });

  if (settings.particle_contacts) {
    std::visit([&](const auto& l) { sphere_contacts(l); }, law);
  } else {
    std::fill(touching_.begin(), touching_.end(), 0);  // no pair touches
    pair_slots_zero_apart_ = keep_pair_loads || !one_pass_;
    if (pair_slots_zero_apart_) {  // the gather reads them
      const std::size_t np = neighbours_.pairs().size();
      pair_f_.assign(np, Vec3::Zero());
      pair_ti_.assign(np, Vec3::Zero());
      pair_tj_.assign(np, Vec3::Zero());
    }
  }
  update_bonds(bonds, p, settings.dt, time, bond_out_);

  if (one_pass_) {
    add_pair_loads(p, bonds.pair.data(), nullptr, bond_out_.f_i.data(), bond_out_.t_i.data(), bond_out_.t_j.data(), 0,
                   bonds.size());
  } else {
    // The gather pass: each particle sums its pairs, then its bonds, in increasing order.
    const auto& pairs = neighbours_.pairs();
    const Incidence& inc = neighbours_.incidence();
    const Incidence& binc = bonds.incidence;
    const bool have_bonds = bonds.size() > 0;
    for_each_index(n, [&](std::size_t i) {
      Vec3 f = Vec3::Zero(), t = Vec3::Zero();
      for (std::uint32_t e = inc.start[i]; e < inc.start[i + 1]; ++e) {
        const std::uint32_t k = inc.pair[e];
        if (pairs[k].i == i) {
          f += pair_f_[k];
          t += pair_ti_[k];
        } else {
          f -= pair_f_[k];
          t += pair_tj_[k];
        }
      }
      for (std::uint32_t e = binc.start[i]; e < binc.start[i + 1] && have_bonds; ++e) {
        const std::uint32_t k = binc.pair[e];
        if (bonds.pair[k].i == i) {
          f += bond_out_.f_i[k];
          t += bond_out_.t_i[k];
        } else {
          f -= bond_out_.f_i[k];
          t += bond_out_.t_j[k];
        }
      }
      p.f[i] = base_force(i) + f;
      p.t[i] = base_torque(i) + t;
    });
  }

  std::visit([&](const auto& l) { wall_contacts(l); }, law);
  // Each wall sums its touches in particle order (the slots of the other candidates hold zeros).
  for (std::size_t w = 0; w < walls.size(); ++w) walls[w].force = Vec3::Zero();
  for (std::size_t t = 0; t < wall_touch_slot_.size(); ++t)
    walls[wall_cand_[wall_touch_entry_[t]]].force -= wall_f_[wall_touch_slot_[t]];
}

void System::step() {
  if (!initialised_) initialise();
  Particles& p = particles;
  const double dt = settings.dt, h = 0.5 * dt;
  const std::size_t n = p.size();
  for_each_index(n, [&](std::size_t i) {
    if (p.motion[i] == Motion::free) {
      p.v[i] += h * p.inv_mass[i] * p.f[i];
      p.w[i] += h * p.inv_inertia[i] * p.t[i];
    }
    p.x[i] += dt * p.v[i];
  });
  for (Wall& w : walls) w.origin += dt * w.velocity;
  time += dt;
  ++steps;
  evaluate_forces();
  // Energy audit: work of the walls and of particles with prescribed motion on the free particles.
  auto add_work = [&](double dw) {
    wall_work_ += dw;
    wall_work_abs_ += std::abs(dw);
  };
  for (const Wall& w : walls) add_work(-w.force.dot(w.velocity) * dt);
  for (std::size_t i = 0; i < n; ++i)
    if (p.motion[i] != Motion::free)
      add_work(-((p.f[i] - p.mass[i] * settings.gravity - p.f_ext[i]).dot(p.v[i]) + (p.t[i] - p.t_ext[i]).dot(p.w[i])) * dt);
  if (settings.guard_interval > 0 && steps % settings.guard_interval == 0) check_guards();
  for_each_index(n, [&](std::size_t i) {
    if (p.motion[i] != Motion::free) return;
    p.v[i] += h * p.inv_mass[i] * p.f[i];
    p.w[i] += h * p.inv_inertia[i] * p.t[i];
  });
}

void System::check_guards() {
  const Particles& p = particles;
  auto fail = [&](const std::string& what) {
    throw SimulationError("step " + std::to_string(steps) + " (t = " + std::to_string(time) + " s): " + what);
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const char* bad = !p.x[i].allFinite()   ? "position"
                      : !p.v[i].allFinite() ? "velocity"
                      : !p.w[i].allFinite() ? "spin"
                      : !p.f[i].allFinite() ? "force"
                      : !p.t[i].allFinite() ? "torque"
                                            : nullptr;
    if (bad) fail("particle " + std::to_string(i) + " has a non-finite " + bad);
  }
  const auto& pairs = neighbours_.pairs();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!touching_[k]) continue;
    const auto [i, j] = pairs[k];
    const double overlap = p.radius[i] + p.radius[j] - (p.x[j] - p.x[i]).norm();
    const double limit = settings.max_overlap_fraction * std::min(p.radius[i], p.radius[j]);
    if (overlap > limit) {
      std::ostringstream o;
      o << "contact of particles " << i << " and " << j << " overlaps " << overlap << " m, above "
        << settings.max_overlap_fraction << " x the smaller radius (" << limit << " m); radii " << p.radius[i]
        << " and " << p.radius[j] << " m at (" << p.x[i].transpose() << ") and (" << p.x[j].transpose() << ") m";
      for (std::size_t q : {i, j}) {
        std::string touching;
        for (std::size_t w = 0; w < walls.size(); ++w)
          if (wall_touching_[q * walls.size() + w]) touching += (touching.empty() ? "" : ", ") + walls[w].name;
        o << "; particle " << q << " touches " << (touching.empty() ? "no wall" : "walls " + touching);
      }
      fail(o.str());
    }
  }
  const double wall_limit = std::min(1.0, settings.max_overlap_fraction);  // a centre through a wall
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t w = 0; w < walls.size(); ++w) {
      WallTouch t;
      if (wall_touching_[i * walls.size() + w] && touch(walls[w], p.x[i], p.radius[i], t) &&
          t.overlap > wall_limit * p.radius[i]) {
        std::ostringstream o;
        o << "particle " << i << " overlaps wall '" << walls[w].name << "' by " << t.overlap << " m, above "
          << wall_limit << " x its radius";
        fail(o.str());
      }
    }
  if (settings.max_energy_gain > 0.0) {
    const double kinetic = kinetic_energy(), elastic = elastic_energy();
    const double energy = kinetic + potential_energy() + elastic;
    if (!energy_ref_set_) {
      energy_ref_ = energy - wall_work_;
      energy_ref_set_ = true;
    }
    energy_scale_ = std::max(energy_scale_, kinetic + elastic);
    const double gain = energy - wall_work_ - energy_ref_;
    const double scale = energy_scale_ + wall_work_abs_ + 1e-12 * std::abs(energy_ref_);
    if (gain > settings.max_energy_gain * scale) {
      std::ostringstream o;
      o << "the energy grew by " << gain << " J more than the walls' work (energy scale " << scale
        << " J, limit " << settings.max_energy_gain << " x that; kinetic " << kinetic << " J, elastic " << elastic
        << " J): the integration is unstable (dt = " << settings.dt << " s against the Rayleigh time "
        << rayleigh_time_step(*this) << " s) or a force does work it should not";
      fail(o.str());
    }
  }
}

double System::potential_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (particles.motion[i] == Motion::free)
      e -= (particles.mass[i] * settings.gravity + particles.f_ext[i]).dot(particles.x[i]);
  return e;
}

double System::elastic_energy() const {
  // Each contact's stored energy as its law reports it (normal and tangential springs), plus the bonds'.
  return std::visit(
      [&](const auto& law) {
        const Particles& p = particles;
        double e = bonds.total_energy();
        const auto& pairs = neighbours_.pairs();
        for (std::size_t k = 0; k < pairs.size(); ++k) {
          if (!touching_[k]) continue;
          const auto [i, j] = pairs[k];
          ContactState s;
          s.overlap = p.radius[i] + p.radius[j] - (p.x[j] - p.x[i]).norm();
          s.Rstar = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
          if (s.overlap > 0.0) e += law.stored_energy(materials.pair(p.material[i], p.material[j]), s, history_[k]);
        }
        for (std::size_t i = 0; i < p.size(); ++i)
          for (std::size_t w = 0; w < walls.size(); ++w) {
            const std::size_t slot = i * walls.size() + w;
            WallTouch t;
            if (!wall_touching_[slot] || !touch(walls[w], p.x[i], p.radius[i], t)) continue;
            ContactState s;
            s.overlap = t.overlap;
            s.Rstar = p.radius[i];
            e += law.stored_energy(materials.wall_pair(p.material[i], walls[w].material), s, wall_history_[slot]);
          }
        return e;
      },
      law);
}

double System::max_overlap_ratio() const {
  const Particles& p = particles;
  const auto& pairs = neighbours_.pairs();
  double worst = 0.0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!touching_[k]) continue;
    const auto [i, j] = pairs[k];
    const double overlap = p.radius[i] + p.radius[j] - (p.x[j] - p.x[i]).norm();
    worst = std::max(worst, overlap / std::min(p.radius[i], p.radius[j]));
  }
  return worst;
}

Vec3 System::pair_force(std::size_t k) const {
  if (!keep_pair_loads) throw std::logic_error("System::pair_force needs keep_pair_loads = true before the evaluation");
  return touching_[k] ? pair_f_[k] : Vec3::Zero();
}

std::size_t System::contact_count() const {
  return static_cast<std::size_t>(std::count(touching_.begin(), touching_.end(), std::uint8_t{1}));
}
std::size_t System::wall_contact_count() const {
  return static_cast<std::size_t>(std::count(wall_touching_.begin(), wall_touching_.end(), std::uint8_t{1}));
}

double System::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (particles.motion[i] == Motion::free)
      e += 0.5 * particles.mass[i] * particles.v[i].squaredNorm() +
         0.5 / particles.inv_inertia[i] * particles.w[i].squaredNorm();
  return e;
}

double rayleigh_time_step(const System& s) {
  double t = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    t = std::min(t, rayleigh_time(s.materials.material(s.particles.material[i]), s.particles.radius[i]));
  return t;
}

}  // namespace dem
