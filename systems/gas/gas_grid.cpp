// SPDX-License-Identifier: MIT
// build_fluid_grid: the sparse cut-cell MAC grid of the pipe, from the shared analytic
// geometry (pipe_signed_distance / pipe_wall_query). See docs/gas.md.
#include "systems/gas/gas_grid.hpp"
#include "systems/gas/gas_parallel.hpp"
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace elbow {
namespace {

int grid_axis_of(const Vec3& a, int& sign, const char* what) {
  int ax = 0;
  for (int d = 1; d < 3; ++d)
    if (std::abs(a[d]) > std::abs(a[ax])) ax = d;
  if (std::abs(std::abs(a[ax]) - 1.0) > 1e-9)
    throw std::invalid_argument(std::string("gas grid: the pipe ") + what +
                                " axis must be a coordinate axis");
  sign = a[ax] > 0 ? 1 : -1;
  return ax;
}

// The pipe's signed distance with the two straight end legs continued beyond the open end
// planes (points near an end are moved along that leg's axis into the leg, where the
// lateral distance does not change). This keeps end caps, if the geometry has any, out of
// the gas grid and gives the ghost layers their cross-section.
struct ExtendedPipe {
  const PipeSystem& pipe;
  double h;
  bool periodic;
  double leg_length;

  Vec3 shifted(const Vec3& p) const {
    const double R = pipe.radius;
    const Vec3& a = pipe.inlet_axis;
    double s = (p - pipe.inlet_point).dot(a);
    if (periodic) return p + (0.5 * leg_length - s) * a;
    Vec3 radial = p - pipe.inlet_point - s * a;
    if (s < 2 * h && s > -4 * h && radial.norm() < R + 4 * h) return p + (2 * h - s) * a;
    const Vec3& b = pipe.outlet_axis;
    double so = (p - pipe.outlet_point).dot(b);
    Vec3 radial_o = p - pipe.outlet_point - so * b;
    if (so > -2 * h && so < 4 * h && radial_o.norm() < R + 4 * h) return p + (-2 * h - so) * b;
    return p;
  }
  double phi(const Vec3& p) const { return pipe_signed_distance(pipe, shifted(p)); }
  PipeWallPoint query(const Vec3& p) const { return pipe_wall_query(pipe, shifted(p)); }
};

// Open fraction of the square face (centre c, normal axis a, side h): n x n samples with a
// linear coverage ramp of one sample width (anti-aliased), exact for planar walls.
double face_fraction(const ExtendedPipe& ep, const Vec3& c, int a, double h, double phi_c) {
  if (phi_c < -0.72 * h) return 1.0;
  if (phi_c > 0.72 * h) return 0.0;
  constexpr int n = 8;
  const int t1 = (a + 1) % 3, t2 = (a + 2) % 3;
  const double s = h / n;
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      Vec3 p = c;
      p[t1] += (i + 0.5) * s - 0.5 * h;
      p[t2] += (j + 0.5) * s - 0.5 * h;
      sum += std::clamp(0.5 - ep.phi(p) / s, 0.0, 1.0);
    }
  return sum / (n * n);
}

double volume_fraction(const ExtendedPipe& ep, const Vec3& c, double h, double phi_c) {
  if (phi_c < -0.87 * h) return 1.0;
  if (phi_c > 0.87 * h) return 0.0;
  constexpr int n = 4;
  const double s = h / n;
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        Vec3 p =
            c + Vec3((i + 0.5) * s - 0.5 * h, (j + 0.5) * s - 0.5 * h, (k + 0.5) * s - 0.5 * h);
        sum += std::clamp(0.5 - ep.phi(p) / s, 0.0, 1.0);
      }
  return sum / (n * n * n);
}

// Dense cell classes of phase 1.
enum : std::uint8_t { no_cell = 0, fluid_cell = 1, inlet_ghost_cell = 2, outlet_ghost_cell = 3 };

// The grid as it is built, phase by phase (docs/gas.md, "Grid"): dense cells are classified,
// the candidates get their minus-face fractions, the kept ones are numbered (fluid first,
// ghosts after), then faces, wall links and cell geometry follow.
struct GridBuilder {
  GridBuilder(const PipeSystem& p, const FluidGridOptions& o, double leg)
      : pipe(p), opt(o), h(o.cell_size), extended{p, o.cell_size, o.periodic, leg} {}
  const PipeSystem& pipe;
  const FluidGridOptions& opt;
  double h;
  FluidGrid g;
  ExtendedPipe extended;
  int nx = 0, ny = 0, nz = 0;
  std::size_t ndense = 0;
  std::vector<std::uint8_t> cell_class; // per dense cell
  std::vector<double> centre_phi;       // per dense cell: signed distance of the centre
  std::vector<std::size_t> candidates;  // dense ids with a class
  std::vector<std::int32_t> candidate_of;
  std::array<std::vector<double>, 3> alpha; // per candidate: open fraction of its minus faces
  std::vector<std::size_t> order;           // candidate index of each final cell

  Vec3 centre(int i, int j, int k) const {
    return Vec3(g.origin[0] + (i + 0.5) * h, g.origin[1] + (j + 0.5) * h,
                g.origin[2] + (k + 0.5) * h);
  }
  Vec3 dense_centre(std::size_t id) const {
    return centre(int(id % nx), int((id / nx) % ny), int(id / (std::size_t(nx) * ny)));
  }
  Vec3 face_centre(std::size_t q, int a) const {
    Vec3 c = centre(g.ci[q], g.cj[q], g.ck[q]);
    c[a] -= 0.5 * h;
    return c;
  }
  int wrap(int v, int d) const {
    if (d == g.periodic_axis) return (v + g.dims[d]) % g.dims[d];
    return v;
  }
  std::int64_t dense_id(int i, int j, int k) const {
    if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return -1;
    return i + std::int64_t(nx) * (j + std::int64_t(ny) * k);
  }
  std::int64_t neighbour_dense(std::size_t id, int dir) const {
    int ijk[3] = {int(id % nx), int((id / nx) % ny), int(id / (std::size_t(nx) * ny))};
    const int a = dir / 2;
    ijk[a] = wrap(ijk[a] + ((dir & 1) ? 1 : -1), a);
    return dense_id(ijk[0], ijk[1], ijk[2]);
  }

  // The pipe the grid can take: straight end legs of at least 4 cells along coordinate axes.
  void check_pipe() {
    using Kind = PipeSegmentSpec::Kind;
    if (!(h > 0)) throw std::invalid_argument("gas grid: cell_size must be > 0");
    if (pipe.segments.empty()) throw std::invalid_argument("gas grid: empty pipe");
    if (pipe.segments.front().kind != Kind::straight || pipe.segments.back().kind != Kind::straight)
      throw std::invalid_argument("gas grid: the first and last pipe pieces must be straight");
    g.h = h;
    g.pipe_radius = pipe.radius;
    g.inlet_axis = grid_axis_of(pipe.inlet_axis, g.inlet_sign, "inlet");
    g.outlet_axis = grid_axis_of(pipe.outlet_axis, g.outlet_sign, "outlet");
    g.inlet_point = pipe.inlet_point;
    g.outlet_point = pipe.outlet_point;
    if (opt.periodic) {
      if (pipe.segments.size() != 1)
        throw std::invalid_argument("gas grid: periodic needs a single straight leg");
      g.periodic_axis = g.inlet_axis;
    } else {
      const double out_leg = pipe.segments.back().s_end - pipe.segments.back().s_begin;
      if (extended.leg_length < 4 * h || out_leg < 4 * h)
        throw std::invalid_argument("gas grid: end legs must be at least 4 cells long");
    }
  }

  // Grid alignment: inlet and outlet planes on face planes; the inlet axis through faces
  // or centres along the other axes (along the outlet axis wherever the outlet plane puts
  // it). Outlet and inlet normal to the same axis: their distance must be a multiple of h.
  void place() {
    Aabb box = pipe_bounds(pipe);
    const int ia = g.inlet_axis, oa = g.outlet_axis;
    if (!opt.periodic && oa == ia) {
      const double n = (pipe.outlet_point[oa] - pipe.inlet_point[oa]) / h;
      if (std::abs(n - std::round(n)) > 1e-6)
        throw std::invalid_argument(
            "gas grid: the inlet and outlet planes are " + std::to_string(std::abs(n * h)) +
            " m apart, not a whole number of cells: choose gas.cell_size to divide it");
    }
    for (int d = 0; d < 3; ++d) {
      const double lo = box.lo[d] - 2 * h, hi = box.hi[d] + 2 * h;
      double ref = pipe.inlet_point[d];
      if (!opt.periodic && d == oa && d != ia)
        ref = pipe.outlet_point[d];
      else if (d != ia && opt.axis_through_cell_centres)
        ref -= 0.5 * h;
      if (d == ia && opt.periodic) {
        const double n = extended.leg_length / h;
        if (std::abs(n - std::round(n)) > 1e-6)
          throw std::invalid_argument("gas grid: periodic leg length must be a multiple of h");
        const int len = int(std::lround(n));
        g.dims[d] = len;
        g.origin[d] = g.inlet_sign > 0 ? ref : ref - len * h;
        continue;
      }
      const int below = int(std::ceil((ref - lo) / h));
      g.origin[d] = ref - below * h;
      g.dims[d] = int(std::ceil((hi - g.origin[d]) / h));
    }
    nx = g.dims[0], ny = g.dims[1], nz = g.dims[2];
    ndense = std::size_t(nx) * ny * nz;
  }

  // 1. Classify the dense cells: fluid, inlet ghost, outlet ghost, or none.
  void classify_cells() {
    const double R = pipe.radius;
    cell_class.assign(ndense, no_cell);
    centre_phi.assign(ndense, 1e9);
    gas::parallel_blocks(
        std::size_t(nz),
        [&](std::size_t k0, std::size_t k1) {
          for (std::size_t k = k0; k < k1; ++k)
            for (int j = 0; j < ny; ++j)
              for (int i = 0; i < nx; ++i) {
                const std::size_t id = i + std::size_t(nx) * (j + std::size_t(ny) * k);
                const Vec3 c = centre(i, j, int(k));
                std::uint8_t kind = fluid_cell;
                if (!opt.periodic) {
                  const double s_in = (c - pipe.inlet_point).dot(pipe.inlet_axis);
                  const double r_in = (c - pipe.inlet_point - s_in * pipe.inlet_axis).norm();
                  const double s_out = (c - pipe.outlet_point).dot(pipe.outlet_axis);
                  const double r_out = (c - pipe.outlet_point - s_out * pipe.outlet_axis).norm();
                  if (s_in < 0 && r_in < R + 3 * h) {
                    if (s_in < -h) continue;
                    kind = inlet_ghost_cell;
                  } else if (s_out > 0 && r_out < R + 3 * h) {
                    if (s_out > h) continue;
                    kind = outlet_ghost_cell;
                  }
                }
                const double ph = extended.phi(c);
                centre_phi[id] = ph;
                if (ph < 0.87 * h) cell_class[id] = kind;
              }
        },
        1);
  }

  // 2. Number the candidates and compute their minus-face fractions; a candidate is kept
  // when any of its faces is open.
  std::vector<std::uint8_t> face_fractions() {
    for (std::size_t id = 0; id < ndense; ++id)
      if (cell_class[id]) candidates.push_back(id);
    for (auto& v : alpha)
      v.assign(ndense ? candidates.size() : 0, 0.0);
    candidate_of.assign(ndense, -1);
    for (std::size_t c = 0; c < candidates.size(); ++c)
      candidate_of[candidates[c]] = std::int32_t(c);
    gas::parallel_blocks(
        candidates.size(),
        [&](std::size_t b, std::size_t e) {
          for (std::size_t c = b; c < e; ++c) {
            const std::size_t id = candidates[c];
            const Vec3 cc = dense_centre(id);
            for (int a = 0; a < 3; ++a) {
              const std::int64_t m = neighbour_dense(id, dir_minus(a));
              if (m < 0 || !cell_class[m]) continue;
              if (cell_class[m] != fluid_cell && cell_class[id] != fluid_cell &&
                  cell_class[m] != cell_class[id])
                continue;
              Vec3 fc = cc;
              fc[a] -= 0.5 * h;
              alpha[a][c] = face_fraction(extended, fc, a, h, extended.phi(fc));
            }
          }
        },
        256);
    std::vector<std::uint8_t> keep(candidates.size(), 0);
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const std::size_t id = candidates[c];
      bool open = false;
      for (int a = 0; a < 3; ++a) {
        if (alpha[a][c] > 0) open = true;
        const std::int64_t p = neighbour_dense(id, dir_plus(a));
        if (p >= 0 && candidate_of[p] >= 0 && alpha[a][candidate_of[p]] > 0) open = true;
      }
      keep[c] = open;
    }
    return keep;
  }

  // 3. The final numbering: fluid cells first, then ghosts (dense order within each), and
  // the six neighbours of each.
  void number_cells(const std::vector<std::uint8_t>& keep) {
    g.dense.assign(ndense, -1);
    for (int pass = 0; pass < 2; ++pass)
      for (std::size_t c = 0; c < candidates.size(); ++c)
        if (keep[c] && ((cell_class[candidates[c]] == fluid_cell) == (pass == 0)))
          order.push_back(c);
    const std::size_t n = order.size();
    g.n_cells = n;
    g.n_fluid = 0;
    for (std::size_t c : order)
      if (cell_class[candidates[c]] == fluid_cell) ++g.n_fluid;
    g.ci.resize(n);
    g.cj.resize(n);
    g.ck.resize(n);
    g.kind.resize(n);
    for (std::size_t q = 0; q < n; ++q) {
      const std::size_t id = candidates[order[q]];
      g.dense[id] = std::int32_t(q);
      g.ci[q] = int(id % nx);
      g.cj[q] = int((id / nx) % ny);
      g.ck[q] = int(id / (std::size_t(nx) * ny));
      g.kind[q] = std::uint8_t(cell_class[id] - 1);
    }
    for (int dir = 0; dir < 6; ++dir) {
      g.nb[dir].assign(n, -1);
      for (std::size_t q = 0; q < n; ++q) {
        const std::int64_t m = neighbour_dense(candidates[order[q]], dir);
        if (m >= 0) g.nb[dir][q] = g.dense[m];
      }
    }
  }

  // What a face between cells of these kinds is.
  static FaceKind face_kind(FluidCellKind here, FluidCellKind minus) {
    const bool fluid_side = here == FluidCellKind::fluid || minus == FluidCellKind::fluid;
    if (here == FluidCellKind::fluid && minus == FluidCellKind::fluid) return FaceKind::interior;
    if (here == FluidCellKind::inlet_ghost || minus == FluidCellKind::inlet_ghost)
      return fluid_side ? FaceKind::inlet : FaceKind::ghost;
    if (here == FluidCellKind::outlet_ghost || minus == FluidCellKind::outlet_ghost)
      return fluid_side ? FaceKind::outlet : FaceKind::ghost;
    return FaceKind::ghost;
  }

  // 4. The faces: open fraction, kind, signed distance of the centre, and the inlet and
  // outlet faces.
  void build_faces() {
    const std::size_t n = g.n_cells;
    for (int a = 0; a < 3; ++a) {
      g.open[a].assign(n, 0.0);
      g.face[a].assign(n, std::uint8_t(FaceKind::closed));
      g.face_phi[a].assign(n, 1.0);
      g.active[a].assign(n, 0);
      g.usable[a].assign(n, 0);
      g.wall_link[a].assign(n, -1);
    }
    for (std::size_t q = 0; q < n; ++q)
      for (int a = 0; a < 3; ++a) {
        g.face_phi[a][q] = extended.phi(face_centre(q, a));
        const std::int32_t m = g.nb[dir_minus(a)][q];
        const double open = alpha[a][order[q]];
        if (m < 0 || !(open > 0)) continue;
        g.open[a][q] = open;
        const FaceKind fk = face_kind(FluidCellKind(g.kind[q]), FluidCellKind(g.kind[m]));
        g.face[a][q] = std::uint8_t(fk);
        if ((fk == FaceKind::interior || fk == FaceKind::outlet) && g.face_phi[a][q] < 0)
          g.active[a][q] = 1;
        if (g.face_phi[a][q] < 0) g.usable[a][q] = 1;
        if (fk == FaceKind::inlet) {
          g.inlet_cell.push_back(std::int32_t(q));
          g.inlet_axis_of.push_back(std::uint8_t(a));
          g.inlet_area += open * h * h;
        } else if (fk == FaceKind::outlet) {
          g.outlet_cell.push_back(std::int32_t(q));
          g.outlet_axis_of.push_back(std::uint8_t(a));
          g.outlet_area += open * h * h;
        }
      }
  }

  // The wall's distance from face centre xp towards direction dir, in cells (bisection on
  // the signed distance, at least 1e-3).
  float wall_crossing(const Vec3& xp, double php, int dir) const {
    double lo = 0, hi = 1, flo = php;
    for (int it = 0; it < 30; ++it) {
      const double mid = 0.5 * (lo + hi);
      Vec3 xm = xp;
      xm[dir / 2] += ((dir & 1) ? h : -h) * mid;
      const double fm = extended.phi(xm);
      if ((fm < 0) == (flo < 0))
        lo = mid;
      else
        hi = mid;
    }
    return float(std::max(0.5 * (lo + hi), 1e-3));
  }

  // 5. Wall links of the momentum unknowns: for each active face, the distance to the wall
  // towards each neighbour without a usable unknown.
  void wall_links() {
    auto usable = [&](std::int32_t c, int a) {
      if (c < 0) return false;
      const auto fk = FaceKind(g.face[a][c]);
      return fk != FaceKind::closed && g.face_phi[a][c] < 0;
    };
    for (std::size_t q = 0; q < g.n_cells; ++q)
      for (int a = 0; a < 3; ++a) {
        if (!g.active[a][q]) continue;
        const Vec3 xp = face_centre(q, a);
        const double php = g.face_phi[a][q];
        float theta[6] = {0, 0, 0, 0, 0, 0};
        bool any = false;
        for (int dir = 0; dir < 6; ++dir) {
          const std::int32_t m = g.nb[dir][q];
          if (usable(m, a)) continue;
          Vec3 xn = xp;
          xn[dir / 2] += (dir & 1) ? h : -h;
          const double phn = m >= 0 ? g.face_phi[a][m] : extended.phi(xn);
          any = true;
          // fluid there but no unknown: beyond the ghost layers -> zero gradient; a stored
          // but unusable neighbour sits on the wall -> wall at one cell
          theta[dir] = phn < 0 ? (m < 0 ? -1.0f : 1.0f) : wall_crossing(xp, php, dir);
        }
        if (!any) continue;
        g.wall_link[a][q] = std::int32_t(g.walls.size());
        g.walls.cell.push_back(std::int32_t(q));
        g.walls.axis.push_back(std::uint8_t(a));
        for (int dir = 0; dir < 6; ++dir)
          g.walls.theta[dir].push_back(theta[dir]);
        const PipeWallPoint wq = extended.query(xp);
        g.walls.normal_distance.push_back(std::max(std::abs(wq.signed_distance), 1e-3 * h));
        g.walls.normal.push_back(wq.normal);
      }
  }

  // 6. Cells: wall distance, volume fraction, wall cells (centre within one cell of the wall,
  // whatever the face fractions), and the fluid cell each ghost copies.
  void cell_geometry() {
    const std::size_t n = g.n_cells;
    g.wall_distance.resize(n);
    g.volume_fraction.resize(n);
    g.near_wall.assign(n, 0);
    for (std::size_t q = 0; q < n; ++q) {
      const Vec3 c = centre(g.ci[q], g.cj[q], g.ck[q]);
      const double ph = centre_phi[candidates[order[q]]];
      g.wall_distance[q] = std::max(-ph, 0.0);
      g.volume_fraction[q] = volume_fraction(extended, c, h, ph);
      if (ph > -h) g.near_wall[q] = 1;
      if (q < g.n_fluid) g.fluid_volume += g.volume_fraction[q] * h * h * h;
    }
    g.ghost_source.assign(n - g.n_fluid, -1);
    for (std::size_t q = g.n_fluid; q < n; ++q) {
      int dir;
      if (FluidCellKind(g.kind[q]) == FluidCellKind::inlet_ghost)
        dir = g.inlet_sign > 0 ? dir_plus(g.inlet_axis) : dir_minus(g.inlet_axis);
      else
        dir = g.outlet_sign > 0 ? dir_minus(g.outlet_axis) : dir_plus(g.outlet_axis);
      const std::int32_t s = g.nb[dir][q];
      if (s >= 0 && std::size_t(s) < g.n_fluid) g.ghost_source[q - g.n_fluid] = s;
    }
  }
};

} // namespace

FluidGrid build_fluid_grid(const PipeSystem& pipe, const FluidGridOptions& opt) {
  const double leg =
      pipe.segments.empty() ? 0.0 : pipe.segments.front().s_end - pipe.segments.front().s_begin;
  GridBuilder b(pipe, opt, leg);
  b.check_pipe();
  b.place();
  b.classify_cells();
  b.number_cells(b.face_fractions());
  b.build_faces();
  b.wall_links();
  b.cell_geometry();
  build_face_source_map(b.g);
  return std::move(b.g);
}

} // namespace elbow
