// Fluid::save / Fluid::load (format: include/lbm/checkpoint.hpp).
#include "lbm/checkpoint.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <type_traits>
#include <cstring>
#include <string>
#include <vector>

#include "lbm/errors.hpp"
#include "lbm/fluid.hpp"

namespace lbm {
namespace {

constexpr std::uint64_t kPrime = 1099511628211ull, kOffset = 14695981039346656037ull;

std::uint64_t hash_bytes(const void* data, std::size_t n) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  std::uint64_t h = kOffset;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * kPrime;
  }
  for (; i < n; ++i) h = (h ^ p[i]) * kPrime;
  return h;
}

struct Piece {
  const void* data;
  std::size_t bytes;
};

// small serialisation buffer
struct Buf {
  std::vector<unsigned char> b;
  template <class T>
  void put(const T& v) {
    const unsigned char* p = reinterpret_cast<const unsigned char*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
  }
};
struct Rd {
  const unsigned char* p;
  std::size_t n, pos = 0;
  template <class T>
  T get() {
    if (pos + sizeof(T) > n) throw CheckpointError("checkpoint: truncated block");
    T v;
    std::memcpy(&v, p + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
};

void put_sphere(Buf& B, const Sphere& s) {
  for (int a = 0; a < 3; ++a) B.put(s.x[a]);
  B.put(s.r);
  for (int a = 0; a < 3; ++a) B.put(s.v[a]);
  for (int a = 0; a < 3; ++a) B.put(s.w[a]);
  B.put(double(s.fixed ? 1.0 : 0.0));
}
Sphere get_sphere(Rd& R) {
  Sphere s;
  for (int a = 0; a < 3; ++a) s.x[a] = R.get<double>();
  s.r = R.get<double>();
  for (int a = 0; a < 3; ++a) s.v[a] = R.get<double>();
  for (int a = 0; a < 3; ++a) s.w[a] = R.get<double>();
  s.fixed = R.get<double>() != 0.0;
  return s;
}

// Parameters that must be identical in the Fluid that loads the file.
std::vector<std::pair<std::string, double>> param_block(const FluidParams& p) {
  std::vector<std::pair<std::string, double>> v = {
      {"dx", p.dx},   {"dt", p.dt}, {"rho", p.rho}, {"eta", p.eta}, {"collision", double(int(p.collision))},
      {"magic", p.magic}, {"interpolated_bb", p.interpolated_bb ? 1.0 : 0.0},
      {"average_forces", p.average_forces ? 1.0 : 0.0}};
  for (int f = 0; f < 6; ++f) {
    const std::string n = std::string("face ") + face_name(f);
    v.push_back({n + " type", double(int(p.faces[f].type))});
    for (int a = 0; a < 3; ++a) v.push_back({n + " velocity", p.faces[f].velocity[a]});
    v.push_back({n + " pressure", p.faces[f].pressure});
  }
  return v;
}

}  // namespace

void Fluid::save(const std::string& path) const {
  if (failed_step_ > 0)
    throw CheckpointError("checkpoint: not written to " + path + ": the fluid aborted at time step " +
                          std::to_string(failed_step_) + " and its state is not a valid LBM state");
  // payload: small state block, spheres, owner field, populations, forces
  Buf S;
  S.put(std::int64_t(step_));
  S.put(max_mach_);
  S.put(max_mach_seen_);
  S.put(std::uint8_t(warned_mach_));
  S.put(std::uint8_t(geometry_dirty_));
  for (int a = 0; a < 3; ++a) S.put(p_.body_accel[a]);
  S.put(std::uint64_t(spheres_.size()));
  for (const Sphere& s : spheres_) put_sphere(S, s);
  S.put(std::uint64_t(flagged_.size()));
  for (const Sphere& s : flagged_) put_sphere(S, s);
  S.put(std::uint64_t(force_lat_.size()));
  for (double v : force_lat_) S.put(v);
  for (double v : torque_lat_) S.put(v);
  for (double v : force_si_) S.put(v);   // published (possibly two-step mean) values
  for (double v : torque_si_) S.put(v);
  S.put(std::uint64_t(force_prev_lat_.size()));
  for (double v : force_prev_lat_) S.put(v);
  for (double v : torque_prev_lat_) S.put(v);
  S.put(std::uint8_t(L_.swapped ? 1 : 0));  // version 3
  S.put(std::uint64_t(bfl_mass_.debt.size()));  // version 4: BFL mass balance
  for (double v : bfl_mass_.debt) S.put(v);
  for (double v : bfl_mass_.last_links) S.put(v);
  const std::uint64_t small = S.b.size();
  // populations are written as doubles whatever the storage (pop_t): files are the same for
  // both builds, and float -> double -> float is exact, so a single-precision run resumes exactly
  dvector fwide;
  const void* fdata = L_.fA.data();
  if constexpr (!std::is_same_v<pop_t, double>) {
    fwide.resize(L_.fA.size());
    for (std::size_t e = 0; e < fwide.size(); ++e) fwide[e] = pop_get(L_.fA.data(), long(e), int(e / g_.N));
    fdata = fwide.data();
  }
  std::vector<Piece> pieces = {{&small, sizeof small},
                               {S.b.data(), S.b.size()},
                               {L_.owner.data(), L_.owner.size() * sizeof(std::int32_t)},
                               {fdata, L_.fA.size() * sizeof(double)}};
  std::uint64_t payload = 0, hash = kOffset;
  for (const Piece& pc : pieces) {
    payload += pc.bytes;
    hash = (hash ^ hash_bytes(pc.data, pc.bytes)) * kPrime;
  }
  Buf H;
  for (char c : checkpoint::kMagic) H.put(c);
  H.put(checkpoint::kVersion);
  const auto pb = param_block(p_);
  const std::uint32_t header_bytes = std::uint32_t(8 + 4 + 4 + 4 * 4 + 8 + 8 + 4 + pb.size() * 8);
  H.put(header_bytes);
  H.put(std::int32_t(g_.nx));
  H.put(std::int32_t(g_.ny));
  H.put(std::int32_t(g_.nz));
  H.put(std::int32_t(d3q19::Q));
  H.put(payload);
  H.put(hash);
  H.put(std::uint32_t(pb.size()));
  for (const auto& kv : pb) H.put(kv.second);

  const std::string tmp = path + ".tmp";
  std::FILE* fp = std::fopen(tmp.c_str(), "wb");
  if (!fp) throw CheckpointError("checkpoint: cannot open " + tmp + " for writing: " + std::strerror(errno));
  bool ok = std::fwrite(H.b.data(), 1, H.b.size(), fp) == H.b.size();
  for (const Piece& pc : pieces) ok = ok && std::fwrite(pc.data, 1, pc.bytes, fp) == pc.bytes;
  ok = (std::fflush(fp) == 0) && ok;
  ok = (std::fclose(fp) == 0) && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw CheckpointError("checkpoint: write to " + tmp + " failed: " + std::strerror(errno));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string e = std::strerror(errno);
    std::remove(tmp.c_str());
    throw CheckpointError("checkpoint: cannot rename " + tmp + " to " + path + ": " + e);
  }
}

void Fluid::load(const std::string& path) {
  std::FILE* fp = std::fopen(path.c_str(), "rb");
  if (!fp) throw CheckpointError("checkpoint: cannot open " + path + ": " + std::strerror(errno));
  struct Closer {
    std::FILE* f;
    ~Closer() { std::fclose(f); }
  } closer{fp};
  std::fseek(fp, 0, SEEK_END);
  const long fsize = std::ftell(fp);
  std::fseek(fp, 0, SEEK_SET);
  const std::size_t fixed_hdr = 8 + 4 + 4;
  if (fsize < long(fixed_hdr)) throw CheckpointError("checkpoint: " + path + " is too short to be a checkpoint");
  std::vector<unsigned char> h0(fixed_hdr);
  if (std::fread(h0.data(), 1, fixed_hdr, fp) != fixed_hdr) throw CheckpointError("checkpoint: cannot read " + path);
  if (std::memcmp(h0.data(), checkpoint::kMagic, 8) != 0)
    throw CheckpointError("checkpoint: " + path + " is not an LBM checkpoint (bad magic)");
  std::uint32_t version, header_bytes;
  std::memcpy(&version, h0.data() + 8, 4);
  std::memcpy(&header_bytes, h0.data() + 12, 4);
  if (version < checkpoint::kOldestVersion || version > checkpoint::kVersion)
    throw CheckpointError("checkpoint: " + path + " has version " + std::to_string(version) + ", this build reads " +
                          std::to_string(checkpoint::kOldestVersion) + " .. " + std::to_string(checkpoint::kVersion));
  if (header_bytes < fixed_hdr || long(header_bytes) > fsize)
    throw CheckpointError("checkpoint: " + path + " has a corrupt header size");
  std::vector<unsigned char> hb(header_bytes - fixed_hdr);
  if (std::fread(hb.data(), 1, hb.size(), fp) != hb.size()) throw CheckpointError("checkpoint: cannot read header");
  Rd R{hb.data(), hb.size()};
  const int nx = R.get<std::int32_t>(), ny = R.get<std::int32_t>(), nz = R.get<std::int32_t>(), Q = R.get<std::int32_t>();
  if (nx != g_.nx || ny != g_.ny || nz != g_.nz || Q != d3q19::Q)
    throw CheckpointError("checkpoint: " + path + " is for a " + std::to_string(nx) + "x" + std::to_string(ny) + "x" +
                          std::to_string(nz) + " lattice, this fluid is " + std::to_string(g_.nx) + "x" +
                          std::to_string(g_.ny) + "x" + std::to_string(g_.nz));
  const std::uint64_t payload = R.get<std::uint64_t>(), hash = R.get<std::uint64_t>();
  const std::uint32_t np = R.get<std::uint32_t>();
  const auto pb = param_block(p_);
  if (np != pb.size()) throw CheckpointError("checkpoint: parameter block size mismatch");
  for (const auto& kv : pb) {
    const double v = R.get<double>();
    if (std::memcmp(&v, &kv.second, sizeof v) != 0) {
      char b[160];
      std::snprintf(b, sizeof b, " = %.17g in the checkpoint but %.17g in this fluid", v, kv.second);
      throw CheckpointError("checkpoint: " + path + ": parameter " + kv.first + b);
    }
  }
  if (std::uint64_t(fsize) != header_bytes + payload)
    throw CheckpointError("checkpoint: " + path + " has " + std::to_string(fsize) + " bytes, expected " +
                          std::to_string(header_bytes + payload) + " (truncated or corrupt)");
  std::uint64_t small;
  if (std::fread(&small, 1, 8, fp) != 8) throw CheckpointError("checkpoint: cannot read payload");
  if (small > payload) throw CheckpointError("checkpoint: corrupt payload");
  std::vector<unsigned char> sb(small);
  std::vector<std::int32_t> owner(g_.N);
  dvector fA(d3q19::Q * g_.N);
  if (std::fread(sb.data(), 1, small, fp) != small ||
      std::fread(owner.data(), sizeof(std::int32_t), owner.size(), fp) != owner.size() ||
      std::fread(fA.data(), sizeof(double), fA.size(), fp) != fA.size())
    throw CheckpointError("checkpoint: cannot read payload of " + path);
  if (8 + small + owner.size() * 4 + fA.size() * 8 != payload) throw CheckpointError("checkpoint: payload size mismatch");
  std::uint64_t hh = kOffset;
  hh = (hh ^ hash_bytes(&small, 8)) * kPrime;
  hh = (hh ^ hash_bytes(sb.data(), sb.size())) * kPrime;
  hh = (hh ^ hash_bytes(owner.data(), owner.size() * 4)) * kPrime;
  hh = (hh ^ hash_bytes(fA.data(), fA.size() * 8)) * kPrime;
  if (hh != hash) throw CheckpointError("checkpoint: " + path + " fails its checksum (corrupt)");
  Rd S{sb.data(), sb.size()};
  const long step = long(S.get<std::int64_t>());
  const double mm = S.get<double>(), mms = S.get<double>();
  const bool warned = S.get<std::uint8_t>() != 0, dirty = S.get<std::uint8_t>() != 0;
  double acc[3];
  for (int a = 0; a < 3; ++a) acc[a] = S.get<double>();
  SphereSet sph(S.get<std::uint64_t>());
  for (auto& s : sph) s = get_sphere(S);
  SphereSet flg(S.get<std::uint64_t>());
  for (auto& s : flg) s = get_sphere(S);
  std::vector<double> F(S.get<std::uint64_t>()), T(F.size());
  for (auto& v : F) v = S.get<double>();
  for (auto& v : T) v = S.get<double>();
  std::vector<double> Fs(F.size()), Ts(F.size());
  for (auto& v : Fs) v = S.get<double>();
  for (auto& v : Ts) v = S.get<double>();
  std::vector<double> Fp(S.get<std::uint64_t>()), Tp(Fp.size());
  for (auto& v : Fp) v = S.get<double>();
  for (auto& v : Tp) v = S.get<double>();
  // version 2: two-grid layout (f*_q(x) in slot q at x) == swapped AA layout up to q <-> qbar
  const bool swapped = version >= 3 ? S.get<std::uint8_t>() != 0 : true;
  const bool convert_v2 = version < 3;
  BflMassBalance bfl;  // before version 4: starts afresh (the leak of one step is not carried)
  if (version >= 4) {
    bfl.resize(S.get<std::uint64_t>());
    for (auto& v : bfl.debt) v = S.get<double>();
    for (auto& v : bfl.last_links) v = S.get<double>();
  }
  // ---- commit (nothing above modified the fluid)
  step_ = step;
  max_mach_ = mm;
  max_mach_seen_ = mms;
  warned_mach_ = warned;
  spheres_ = std::move(sph);
  flagged_ = std::move(flg);
  L_.owner = std::move(owner);
  for (std::size_t n = 0; n < g_.N; ++n) L_.fluid[n] = L_.owner[n] < 0 ? 1 : 0;
  sync_owner_ghosts(L_);
  for (std::size_t n = 0; n < g_.N; ++n)
    if (L_.owner[n] == kWallOwner) L_.fluid[n] = 1;  // ghosts are never masked
  {  // copy into the first-touched storage (keeps the pages with the kernel's threads)
    pop_t* dst = L_.fA.data();
    const double* src = fA.data();
    const std::size_t layer = std::size_t(g_.PX) * g_.PY, N = g_.N;
#pragma omp parallel for schedule(static, kLayerChunk) if (g_.interior() >= 32768)
    for (int k = 0; k < g_.nz; ++k) {
      const std::size_t p0 = k == 0 ? 0 : std::size_t(k + 1), p1 = k == g_.nz - 1 ? std::size_t(g_.PZ) : std::size_t(k + 2);
      for (int q = 0; q < d3q19::Q; ++q) {
        const int qd = convert_v2 ? d3q19::opp[q] : q;
        for (std::size_t e = p0 * layer; e < p1 * layer; ++e) pop_set(dst, long(qd * N + e), qd, src[q * N + e]);
      }
    }
  }
  L_.swapped = swapped;
  failed_step_ = 0;
  force_lat_ = std::move(F);
  torque_lat_ = std::move(T);
  force_si_ = std::move(Fs);
  torque_si_ = std::move(Ts);
  force_prev_lat_ = std::move(Fp);
  torque_prev_lat_ = std::move(Tp);
  bfl_mass_ = std::move(bfl);
  set_body_accel(acc[0], acc[1], acc[2]);
  build_link_masks(L_, link_mask_);
  reset_flag_reference();  // the owner field loaded is that of flagged_
  geometry_dirty_ = dirty;
}

}  // namespace lbm
