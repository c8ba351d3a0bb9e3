// MP-12 / MP-13: the closed-form model against an independent brute-force integration of the
// time-varying density field, over the thesis matrix r x z_b0 x T at several times each.
//
// The independent route ("voxel"):
//  * x-y plane: a grid of coarse cells (size H, aligned with every box face) that never straddle
//    a box boundary; a cell entirely inside or outside the drill circle is integrated exactly,
//    a cell cut by the circle is split into n x n sub-cells classified by their centre (the
//    only approximation, refined by n).
//  * z: each column is integrated exactly, piece by piece: rock outside the drill; inside the
//    drill, the original material between zeta_low and zeta_top moved up by the lift s, and
//    untouched rock below zeta_low.
//  * stored / discarded masses: midpoint rule in time over the outflow lambda_vox(zeta_top) zdot
//    split by alpha(t) (lambda_vox from the same lattice).
//  * h: (S_core - M_core d_G) x zdot e_z + (teleport) sum_k mdot_k d_k x d_G from the voxel
//    moments.
// Nothing here uses the model's depth tables, cross-section quadrature or flow integration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/profiles/reference_case.hpp"

namespace spinhold::massprops {
namespace {

struct XyMoments {  // integrals over a plane region of 1, x, y, x^2, y^2, xy
  double a = 0, x = 0, y = 0, xx = 0, yy = 0, xy = 0;
  void add_square(const double xc, const double yc, const double h) {
    const double area = h * h;
    a += area;
    x += area * xc;
    y += area * yc;
    xx += area * (xc * xc + h * h / 12.0);
    yy += area * (yc * yc + h * h / 12.0);
    xy += area * xc * yc;
  }
  void add(const XyMoments& o) {
    a += o.a; x += o.x; y += o.y; xx += o.xx; yy += o.yy; xy += o.xy;
  }
};

struct Cell {
  std::uint32_t boxes = 0;  // boxes whose x-y footprint contains the cell
  XyMoments inside, outside;
};

struct Parts {  // mass moments about D
  double m = 0;
  Vec3 s = Vec3::Zero();
  Mat3 p = Mat3::Zero();
  // Column moments c0..c2 (kg/m^2 . m^k) over an x-y region.
  void add_column(const XyMoments& xy, const double c0, const double c1, const double c2) {
    m += c0 * xy.a;
    s += Vec3(c0 * xy.x, c0 * xy.y, c1 * xy.a);
    Mat3 q;
    q << c0 * xy.xx, c0 * xy.xy, c1 * xy.x,
         c0 * xy.xy, c0 * xy.yy, c1 * xy.y,
         c1 * xy.x, c1 * xy.y, c2 * xy.a;
    p += q;
  }
  void add_point(const double mass, const Vec3& d) {
    m += mass;
    s += mass * d;
    p += mass * d * d.transpose();
  }
  void add(const Parts& o) { m += o.m; s += o.s; p += o.p; }
};

// Integral of rho * z^k over [a, b], k = 0..2, accumulated into c.
void zint(const double rho, const double a, const double b, std::array<double, 3>& c) {
  if (!(b > a)) return;
  c[0] += rho * (b - a);
  c[1] += rho * (b * b - a * a) / 2.0;
  c[2] += rho * (b * b * b - a * a * a) / 3.0;
}

class Voxel {
 public:
  Voxel(const Config& cfg, const double coarse_m, const int sub) : cfg_(cfg) {
    const Body& body = cfg.body;
    Vec3 lo = body.boxes[0].min_m, hi = body.boxes[0].max_m;
    for (int i = 1; i < body.box_count; ++i) {
      lo = lo.cwiseMin(body.boxes[static_cast<std::size_t>(i)].min_m);
      hi = hi.cwiseMax(body.boxes[static_cast<std::size_t>(i)].max_m);
    }
    const double r = cfg.drill.radius_m;
    const int nx = static_cast<int>(std::lround((hi.x() - lo.x()) / coarse_m));
    const int ny = static_cast<int>(std::lround((hi.y() - lo.y()) / coarse_m));
    const double h = coarse_m / sub;
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        const double x0 = lo.x() + i * coarse_m, y0 = lo.y() + j * coarse_m;
        const double xc = x0 + 0.5 * coarse_m, yc = y0 + 0.5 * coarse_m;
        Cell c;
        for (int b = 0; b < body.box_count; ++b) {
          const Box& bx = body.boxes[static_cast<std::size_t>(b)];
          if (xc > bx.min_m.x() && xc < bx.max_m.x() && yc > bx.min_m.y() && yc < bx.max_m.y()) {
            c.boxes |= 1u << b;
          }
        }
        if (c.boxes == 0) continue;
        // Nearest and farthest points of the cell from the drill axis.
        const double nxp = std::fmin(std::fmax(0.0, x0), x0 + coarse_m);
        const double nyp = std::fmin(std::fmax(0.0, y0), y0 + coarse_m);
        const double fx = std::fmax(std::fabs(x0), std::fabs(x0 + coarse_m));
        const double fy = std::fmax(std::fabs(y0), std::fabs(y0 + coarse_m));
        if (nxp * nxp + nyp * nyp >= r * r) {
          c.outside.add_square(xc, yc, coarse_m);
          outside_only_.push_back(c);
          continue;
        }
        if (fx * fx + fy * fy <= r * r) {
          c.inside.add_square(xc, yc, coarse_m);
        } else {
          for (int a = 0; a < sub; ++a) {
            for (int e = 0; e < sub; ++e) {
              const double sx = x0 + (a + 0.5) * h, sy = y0 + (e + 0.5) * h;
              (sx * sx + sy * sy <= r * r ? c.inside : c.outside).add_square(sx, sy, h);
            }
          }
        }
        drill_cells_.push_back(c);
      }
    }
    // Body bottom on the axis (the thesis's -25 m case starts lifting there).
    body_bottom_ = 0.0;
    for (int b = 0; b < body.box_count; ++b) {
      const Box& bx = body.boxes[static_cast<std::size_t>(b)];
      if (bx.min_m.x() < 0 && bx.max_m.x() > 0 && bx.min_m.y() < 0 && bx.max_m.y() > 0) {
        body_bottom_ = std::fmin(body_bottom_, bx.min_m.z());
      }
    }
    // Line density of the drill disc in every slab between box z faces.
    for (int b = 0; b < body.box_count; ++b) {
      faces_.push_back(body.boxes[static_cast<std::size_t>(b)].min_m.z());
      faces_.push_back(body.boxes[static_cast<std::size_t>(b)].max_m.z());
    }
    std::sort(faces_.begin(), faces_.end());
    faces_.erase(std::unique(faces_.begin(), faces_.end()), faces_.end());
    for (std::size_t k = 0; k + 1 < faces_.size(); ++k) {
      const double zm = 0.5 * (faces_[k] + faces_[k + 1]);
      double l = 0.0;
      for (const Cell& c : drill_cells_) {
        for (int b = 0; b < body.box_count; ++b) {
          const Box& bx = body.boxes[static_cast<std::size_t>(b)];
          if (((c.boxes >> b) & 1u) && zm > bx.min_m.z() && zm < bx.max_m.z()) {
            l += bx.density_kgpm3 * c.inside.a;
          }
        }
      }
      slab_lambda_.push_back(l);
    }
    // Constant part: rock in cells the drill never touches, and the lander.
    for (const Cell& c : outside_only_) add_rock_column(c.boxes, c.outside, fixed_);
    fixed_.add_point(cfg.lander.mass_kg, cfg.lander.center_m);
  }

  // Lowest core material for a drill bottom at zb0.
  double zeta_low(const double zb0) const { return std::fmax(body_bottom_, zb0); }
  // Box z faces (sorted): where the line density changes.
  const std::vector<double>& faces() const { return faces_; }

  // Line density lambda (kg/m) of the drill disc just below original depth zeta (the
  // material that leaves the mouth next when zeta is at the mouth).
  double line_density(const double zeta) const {
    for (std::size_t k = 0; k + 1 < faces_.size(); ++k) {
      if (zeta > faces_[k] && zeta <= faces_[k + 1]) return slab_lambda_[k];
    }
    return 0.0;
  }

  // System moments with the core lifted by `lift`, plus point masses at store and discard.
  Parts system(const double zb0, const double lift, const double stored, const double discarded,
               Parts* core) const {
    const double zlow_ = zeta_low(zb0);
    Parts sys = fixed_;
    Parts cp;
    const double zeta_top = -lift;  // original depth now at the mouth
    for (const Cell& c : drill_cells_) {
      add_rock_column(c.boxes, c.outside, sys);
      std::array<double, 3> below{}, moved{};
      for (int b = 0; b < cfg_.body.box_count; ++b) {
        if (!((c.boxes >> b) & 1u)) continue;
        const Box& bx = cfg_.body.boxes[static_cast<std::size_t>(b)];
        const double rho = bx.density_kgpm3;
        zint(rho, bx.min_m.z(), std::fmin(bx.max_m.z(), zlow_), below);
        // Original material in [zlow, zeta_top] now at z = zeta + lift.
        const double a = std::fmax(bx.min_m.z(), zlow_), e = std::fmin(bx.max_m.z(), zeta_top);
        zint(rho, a + lift, e + lift, moved);
      }
      sys.add_column(c.inside, below[0], below[1], below[2]);
      cp.add_column(c.inside, moved[0], moved[1], moved[2]);
    }
    sys.add(cp);
    sys.add_point(stored, cfg_.transfer.store_m);
    sys.add_point(discarded, cfg_.transfer.discard_m);
    if (core) *core = cp;
    return sys;
  }

 private:
  void add_rock_column(const std::uint32_t boxes, const XyMoments& xy, Parts& acc) const {
    std::array<double, 3> c{};
    for (int b = 0; b < cfg_.body.box_count; ++b) {
      if (!((boxes >> b) & 1u)) continue;
      const Box& bx = cfg_.body.boxes[static_cast<std::size_t>(b)];
      zint(bx.density_kgpm3, bx.min_m.z(), bx.max_m.z(), c);
    }
    acc.add_column(xy, c[0], c[1], c[2]);
  }

  Config cfg_;
  double body_bottom_ = 0.0;
  std::vector<double> faces_, slab_lambda_;
  std::vector<Cell> drill_cells_, outside_only_;
  Parts fixed_;
};

struct Errors {
  double mass = 0, core = 0, dg = 0, id = 0, ig = 0, h = 0;
  void max_with(const Errors& o) {
    mass = std::fmax(mass, o.mass); core = std::fmax(core, o.core); dg = std::fmax(dg, o.dg);
    id = std::fmax(id, o.id); ig = std::fmax(ig, o.ig); h = std::fmax(h, o.h);
  }
  double worst() const { return std::fmax(std::fmax(std::fmax(mass, core), std::fmax(dg, id)), std::fmax(ig, h)); }
};

// Compares the model at time t with the voxel integration. Teleport transfer (tau = 0).
Errors compare(const Model& model, const Profiles& prof, const Voxel& vox, const double t,
               const Config& cfg) {
  MassProperties mp;
  EXPECT_EQ(prof.evaluate(model, t, Side::kAfter, mp), Status::kOk);
  // Voxel kinematics from the drill profile: lifted only after contact with zeta_low.
  const Quintic q = Quintic::to_rest(cfg.drill.bottom_z_m, prof.params().start_rate_mps,
                                     prof.params().start_accel_mps2, prof.duration_s());
  const double t_end = prof.duration_s();
  const auto drill_z = [&](const double s) { return s >= t_end ? 0.0 : q.value(s); };
  const double zlow = vox.zeta_low(cfg.drill.bottom_z_m);
  const auto lift_at = [&](const double s) { return std::fmax(0.0, drill_z(s) - zlow); };
  const auto flowing = [&](const double s) { return s >= 0 && s < t_end && drill_z(s) >= zlow; };
  const auto alpha_at = [&](const double s) {
    const double u = std::fmin(std::fmax(s / t_end, 0.0), 1.0);
    const ProfileParams& p = prof.params();
    return p.alpha_start + (p.alpha_end - p.alpha_start) * u * u * (3 - 2 * u);
  };
  // Stored / discarded: midpoint rule in time of alpha * lambda(zeta_top) * zdot, split where
  // the drill reaches the core and where each box face reaches the mouth (own bisection).
  const double t_flow = std::fmin(t, t_end);
  std::vector<double> cuts{0.0, t_flow};
  const auto crossing = [&](const double z_target) {
    double a = 0, b = t_end;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (a + b);
      (drill_z(mid) < z_target ? a : b) = mid;
    }
    return 0.5 * (a + b);
  };
  for (const double f : vox.faces()) {
    if (f > zlow && f < 0.0) cuts.push_back(crossing(zlow - f));
  }
  if (cfg.drill.bottom_z_m < zlow) cuts.push_back(crossing(zlow));
  std::sort(cuts.begin(), cuts.end());
  double stored = 0.0, discarded = 0.0;
  for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
    const double a = cuts[c], b = std::fmin(cuts[c + 1], t_flow);
    if (!(b > a)) continue;
    const int n = 400;
    for (int i = 0; i < n; ++i) {
      const double s = a + (b - a) * (i + 0.5) / n;
      if (!flowing(s)) continue;
      const double out = vox.line_density(-lift_at(s)) * q.rate(s) * (b - a) / n;
      stored += alpha_at(s) * out;
      discarded += (1 - alpha_at(s)) * out;
    }
  }
  Parts core;
  const Parts sys = vox.system(cfg.drill.bottom_z_m, lift_at(t), stored, discarded, &core);
  const double mass = sys.m;
  const Vec3 dg = sys.s / mass;
  const Mat3 id = sys.p.trace() * Mat3::Identity() - sys.p + cfg.lander.inertia_about_center_kgm2;
  const Mat3 ig = id - mass * (dg.squaredNorm() * Mat3::Identity() - dg * dg.transpose());
  Vec3 h = Vec3::Zero();
  if (flowing(t)) {
    const double zd = q.rate(t);
    const double out = vox.line_density(-lift_at(t)) * zd;
    const Vec3 pi = alpha_at(t) * out * cfg.transfer.store_m + (1 - alpha_at(t)) * out * cfg.transfer.discard_m;
    h = (core.s - core.m * dg).cross(Vec3(0, 0, zd)) + pi.cross(dg);
  }
  Errors e;
  e.mass = std::fabs(mass - mp.mass_kg) / mp.mass_kg;
  e.core = std::fabs(core.m - mp.core_mass_kg) / model.initial_core_mass_kg();
  e.dg = (dg - mp.barycenter_m).norm() / mp.barycenter_m.norm();
  e.id = (id - mp.inertia_D_kgm2).norm() / mp.inertia_D_kgm2.norm();
  e.ig = (ig - mp.inertia_G_kgm2).norm() / mp.inertia_G_kgm2.norm();
  e.h = mp.h_rel_Nms.norm() > 0 ? (h - mp.h_rel_Nms).norm() / mp.h_rel_Nms.norm() : h.norm();
  return e;
}

// MP-12: closed form vs voxel on the thesis matrix, four lattice steps; the error shrinks with
// the step and is <= 1e-4 relative at the finest.
TEST(VoxelValidation, ThesisMatrixConvergesToClosedForm) {
  const double coarse = 1.0 / 16.0;
  const int subs[] = {4, 16, 64, 256};  // lattice step on the drill circle: 1/64 .. 1/4096 m
  std::printf("VALIDATION voxel header r_m zb0_m T_s | worst relative error over (mass, core, d_G, "
              "I_D, I_G, h) and (I_G alone) at lattice step h = 1/64, 1/256, 1/1024, 1/4096 m\n");
  for (const double r : {0.5, 1.5}) {
    std::vector<Voxel> vox;  // the lattice depends on the radius only
    for (const int sub : subs) vox.emplace_back(reference_config(r, -22.0, 0.0), coarse, sub);
    for (const double zb : {-25.0, -22.0, -18.0, -6.0}) {
      const Config cfg = reference_config(r, zb, 0.0);
      Model m;
      ASSERT_TRUE(m.init(cfg).ok());
      for (const double t_end : {120.0, 1200.0}) {
        Profiles p;
        ASSERT_TRUE(p.init(m, reference_profile(t_end, false)).ok());
        std::vector<double> times;
        for (const double f : {0.0, 0.2, 0.45, 0.7, 0.85, 0.97, 1.05}) times.push_back(f * t_end);
        if (p.contact_time_s() > 0) times.push_back(0.5 * p.contact_time_s());
        for (int i = 0; i < p.interface_count(); ++i) times.push_back(p.interface_time_s(i) + 0.01 * t_end);
        std::array<Errors, 4> lev{};
        for (std::size_t k = 0; k < vox.size(); ++k) {
          for (const double t : times) lev[k].max_with(compare(m, p, vox[k], t, cfg));
        }
        std::printf("VALIDATION voxel r=%.1f zb0=%.0f T=%.0f", r, zb, t_end);
        for (const Errors& e : lev) std::printf(" | %.1e (I_G %.1e)", e.worst(), e.ig);
        std::printf(" | finest: mass %.1e core %.1e d_G %.1e I_D %.1e I_G %.1e h %.1e\n",
                    lev[3].mass, lev[3].core, lev[3].dg, lev[3].id, lev[3].ig, lev[3].h);
        EXPECT_LE(lev[3].worst(), 1e-4) << r << " " << zb << " " << t_end;
        EXPECT_LT(lev[3].worst(), 0.1 * lev[0].worst()) << "error must shrink with the lattice";
      }
    }
  }
}

// MP-13: I_G stays symmetric, positive definite and satisfies the triangle inequality along
// every trajectory of the matrix (both transfer models).
TEST(PhysicalValidity, InertiaAlongEveryTrajectory) {
  double min_margin = 1e300, min_eig = 1e300;
  for (const double tau : {0.0, 30.0}) {
    for (const double r : {0.5, 1.5}) {
      for (const double zb : {-25.0, -22.0, -18.0, -6.0}) {
        for (const double t_end : {120.0, 1200.0}) {
          Model m;
          ASSERT_TRUE(m.init(reference_config(r, zb, tau)).ok());
          Profiles p;
          ASSERT_TRUE(p.init(m, reference_profile(t_end, false)).ok());
          for (int i = 0; i <= 400; ++i) {
            const double t = (t_end + tau) * 1.02 * i / 400.0;
            MassProperties mp;
            ASSERT_EQ(p.evaluate(m, t, Side::kAfter, mp), Status::kOk);
            const Mat3& ig = mp.inertia_G_kgm2;
            EXPECT_LE((ig - ig.transpose()).cwiseAbs().maxCoeff(), 1e-12 * ig.norm());
            const Vec3 ev = Eigen::SelfAdjointEigenSolver<Mat3>(ig).eigenvalues();
            EXPECT_GT(ev(0), 0.0);
            const double margin = (ev(0) + ev(1) - ev(2)) / ev(2);
            EXPECT_GT(margin, 0.0);
            min_margin = std::fmin(min_margin, margin);
            min_eig = std::fmin(min_eig, ev(0));
          }
        }
      }
    }
  }
  std::printf("VALIDATION inertia_validity min_eigenvalue=%.4e kgm2 min_triangle_margin=%.3f\n",
              min_eig, min_margin);
}

}  // namespace
}  // namespace spinhold::massprops
