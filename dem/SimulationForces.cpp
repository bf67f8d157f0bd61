// Force evaluation: (1) per block of particles, gravity, each touching pair of the half
// neighbour list once (the first particle's share summed at once, the second's stored in the
// pair's slot) and the wall contacts; (2) per particle, the stored shares of the pairs where it
// is second, in ascending partner order; then the modules; then local damping. Every sum runs
// in a fixed order and only its owner writes it, so results are bit-identical for any number
// of threads, with no atomics and no reduction.
//
// Contact law (per pair, n from j to i, overlap delta = r_i + r_j - |x_i - x_j|):
//   normal   Fn = Fe(delta) - c_n v_n,  linear Fe = kn delta, Hertz Fe = 4/3 E* sqrt(R*) delta^1.5
//   shear    Fs <- rotate(Fs) - k_t v_t dt  (incremental, PFC / Cundall & Strack 1979),
//            k_t = ks (linear) or 8 G* sqrt(R* delta) (Mindlin 1949 no-slip);
//            if |Fs| > mu |Fn|: Fs = mu |Fn| Fs/|Fs| (sliding, no dashpot), else Ft = Fs - c_t v_t.
// Torque on each sphere: lever arm to the contact point (r - delta/2 for pairs, |x - p| walls).
// Rolling resistance (law.muR > 0): rollingTorque() below, added to the torque of each contact.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "dem/detail/SimulationImpl.hpp"
#include "dem/detail/TriangleGeometry.hpp"

namespace rockslide::dem {
namespace {

constexpr std::int64_t kBlock = kParticleBlock;

struct Tally {
    double friction = 0.0, damping = 0.0;
};

// One contact of a sphere (index i) with a partner whose velocity at the contact point is
// given (zero for walls). Returns the force on i and writes n x Ft, updates the shear history.
template <bool Hertz>
inline void contactForce(const CompiledLaw& law, const Vec3& n, double delta, double rEff,
                         double meff, const Vec3& vrel, double dt, Vec3& shear, Vec3& force,
                         Vec3& nxFt, Tally& tally) {
    const double vn = vrel.dot(n);
    const Vec3 vt = vrel - vn * n;
    double fe, kn, kt;
    if constexpr (Hertz) {
        const double sq = std::sqrt(rEff * delta);
        fe = (4.0 / 3.0) * law.eStar * sq * delta;
        kn = 2.0 * law.eStar * sq;
        kt = 8.0 * law.gStar * sq;
    } else {
        fe = law.kn * delta;
        kn = law.kn;
        kt = law.ks;
    }
    const double cn = (law.cSqrtN != 0.0 ? law.cSqrtN * std::sqrt(meff * kn) : 0.0) + law.cMassN * meff;
    const double fn = fe - cn * vn;
    // Keep the shear force in the current tangent plane (rigid rotation of the contact).
    Vec3 fs = shear;
    const double fs2 = fs.squaredNorm();
    if (fs2 > 0.0) {
        const double fsn = fs.dot(n);
        if (fsn != 0.0) {
            fs -= fsn * n;
            const double p2 = fs2 - fsn * fsn;  // |fs - (fs.n) n|^2 for a unit n
            if (p2 > 0.0) fs *= std::sqrt(fs2 / p2);
        }
    }
    fs -= (kt * dt) * vt;
    const double lim = law.mu * std::abs(fn);
    const double fsn2 = fs.squaredNorm();
    Vec3 ft;
    if (fsn2 > lim * lim) {
        // Sliding: friction dissipates the work of the tangential force on the relative motion
        // less what the shear spring stored: D = -Ft.vt dt - (|Fs'|^2 - |Fs|^2) / (2 kt).
        fs *= lim / std::sqrt(fsn2);
        ft = fs;
        tally.friction -= ft.dot(vt) * dt;
        if (kt > 0.0) tally.friction -= (lim * lim - fs2) / (2.0 * kt);
        tally.damping += cn * vn * vn * dt;
    } else {
        const double ct = (law.cSqrtT != 0.0 ? law.cSqrtT * std::sqrt(meff * kt) : 0.0) + law.cMassT * meff;
        ft = fs - ct * vt;
        tally.damping += (cn * vn * vn + ct * vt.squaredNorm()) * dt;
    }
    shear = fs;
    force = fn * n + ft;
    nxFt = n.cross(ft);
}

// Rolling resistance, constant directional torque ("type A" of Ai, Chen, Rotter & Ooi 2011,
// Powder Technol. 206, 269, eq. 5; Zhou et al. 1999):
//   M_i = -mu_r R* |Fn| w_roll / |w_roll|,  w_roll = (w_i - w_j) - ((w_i - w_j).n) n,
// the torque on sphere i (sphere j gets -M_i; a wall: w_j = 0). Only the rolling part of the
// relative spin is resisted (twisting about n is not). On its own this torque flips sign every
// step once w_roll is near zero (the known oscillation of type A at rest); so it is capped at
// the torque that brings w_roll to zero within one step, |M| <= |w_roll| / (dt (1/I_i + 1/I_j)),
// and never reverses the relative rolling. What remains at rest is a creep of the order of the
// step's own increment, |w_roll| ~ dt x (the unbalanced torque) / I, not an oscillation.
// Adds the dissipated work M.w_roll dt (>= 0) to `dissipated`; returns M_i.
inline Vec3 rollingTorque(double muR, double rEff, double fn, const Vec3& n, const Vec3& wRel,
                          double invInertiaSum, double dt, double& dissipated) {
    const Vec3 wRoll = wRel - wRel.dot(n) * n;
    const double w = wRoll.norm();
    if (w == 0.0) return Vec3::Zero();
    const double m = std::min(muR * rEff * std::abs(fn), w / (dt * invInertiaSum));
    dissipated += m * w * dt;
    return (-m / w) * wRoll;
}

// A candidate wall contact of one sphere.
struct WallHit {
    Vec3 point;     // closest point on the wall
    Vec3 normal;    // unit, wall -> sphere centre
    double dist;    // signed distance centre - wall along normal
    std::int32_t material;
    std::uint8_t kind;  // 0 face/plane, 1 edge, 2 vertex
    std::int32_t id;    // feature id (for a deterministic order)
};

constexpr int kMaxHits = 24;

double springEnergy(const CompiledLaw& law, double delta, double rEff, const Vec3& shear) {
    double en, kt;
    if (law.hertz) {
        const double sq = std::sqrt(rEff * delta);
        en = 8.0 / 15.0 * law.eStar * sq * delta * delta;
        kt = 8.0 * law.gStar * sq;
    } else {
        en = 0.5 * law.kn * delta * delta;
        kt = law.ks;
    }
    return en + (kt > 0.0 ? 0.5 * shear.squaredNorm() / kt : 0.0);
}

}  // namespace

template <bool Hertz, bool Mixed>
void Simulation::Impl::forcePass(Simulation& sim, int nt, double dt) {
    const auto n = static_cast<std::int64_t>(sim.size());
    const std::int64_t nb = (n + kBlock - 1) / kBlock;
    const Vec3 g = sim.m_settings.gravity;
    const WallMesh& mesh = sim.m_mesh;
    const int nPlanes = static_cast<int>(planes.size());
    if (touchScratch.size() < static_cast<std::size_t>(nt)) touchScratch.resize(static_cast<std::size_t>(nt));
    if (blockSeconds.size() != static_cast<std::size_t>(nb)) blockSeconds.assign(static_cast<std::size_t>(nb), 0.0);
    // Pass 1: pairs, each once. First a branch-free sweep over the block's list entries keeps
    // the touching ones (most entries are not touching, and an unpredictable branch per entry
    // costs more than the distance check), then the contacts are computed from that short list.
#pragma omp parallel num_threads(nt)
    {
    const int tid = omp_get_thread_num();
    std::vector<std::int32_t>& touchK = touchScratch[static_cast<std::size_t>(tid)].k;
    std::vector<std::int32_t>& touchI = touchScratch[static_cast<std::size_t>(tid)].i;
    Vec3 fLoc[kBlock], tLoc[kBlock];  // the block's sums: gravity, own pairs, walls
    WallHit hits[kMaxHits];
    for (int part = tid; part < splitThreads; part += omp_get_num_threads()) {
    for (std::int64_t b = threadBlock[part]; b < std::min(nb, threadBlock[part + 1]); ++b) {
        const double clock0 = omp_get_wtime();
        Tally pairTally;
        const std::int64_t iEnd = std::min(n, (b + 1) * kBlock);
        const std::int32_t kBegin = pairStart[b * kBlock], kEnd = pairStart[iEnd];
        for (std::int64_t i = b * kBlock; i < iEnd; ++i) {
            fLoc[i - b * kBlock] = sim.m_m[i] * g;
            tLoc[i - b * kBlock].setZero();
        }
        touchK.resize(static_cast<std::size_t>(kEnd - kBegin));
        touchI.resize(static_cast<std::size_t>(kEnd - kBegin));
        std::int32_t nTouch = 0;
        for (std::int64_t i = b * kBlock; i < iEnd; ++i) {
            const PosR pi = posr[i];
            for (std::int32_t k = pairStart[i]; k < pairStart[i + 1]; ++k) {
                const PosR& pj = posr[pairJ[k]];
                const double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
                const double rs = pi.r + pj.r;
                const bool touching = dx * dx + dy * dy + dz * dz < rs * rs;
                const std::uint8_t was = pairTouch[k];
                pairTouch[k] = touching;
                if (static_cast<int>(was) > static_cast<int>(touching)) {  // separated (rare)
                    pairShear[k].setZero();  // the history ends
                    pairOut[revPos[k]] = {Vec3::Zero(), Vec3::Zero()};
                }
                touchK[nTouch] = k;
                touchI[nTouch] = static_cast<std::int32_t>(i);
                nTouch += touching;
            }
        }
        for (std::int32_t c = 0; c < nTouch; ++c) {
            const std::int32_t k = touchK[c], i = touchI[c];
            const PosR& pi = posr[i];
            const Motion& qi = motion[i];
            const Vec3 xi(pi.x, pi.y, pi.z), vi(qi.vx, qi.vy, qi.vz), wi(qi.wx, qi.wy, qi.wz);
            const double ri = pi.r;
            {
                const std::int32_t j = pairJ[k];
                const PosR& pj = posr[j];
                const Vec3 d = xi - Vec3(pj.x, pj.y, pj.z);
                const double rj = pj.r;
                const double rs = ri + rj;
                // The same expression as the filter's, so a pair it kept has a positive overlap.
                const double d2 = d.x() * d.x() + d.y() * d.y() + d.z() * d.z();
                const double dist = std::sqrt(d2);
                const Vec3 nrm = dist > 0.0 ? Vec3(d * (1.0 / dist)) : Vec3(0.0, 0.0, 1.0);
                const double delta = rs - dist;
                const double h = 0.5 * delta;
                const Motion& qj = motion[j];
                const Vec3 vrel = (vi - Vec3(qj.vx, qj.vy, qj.vz)) -
                                  ((ri - h) * wi + (rj - h) * Vec3(qj.wx, qj.wy, qj.wz)).cross(nrm);
                const double meff = pairConst[k].meff, rEff = pairConst[k].rEff;
                const CompiledLaw& law = compiled[pairLaw[k]];
                Vec3 force, nxFt;
                if constexpr (Mixed) {
                    if (law.hertz)
                        contactForce<true>(law, nrm, delta, rEff, meff, vrel, dt, pairShear[k], force, nxFt, pairTally);
                    else
                        contactForce<false>(law, nrm, delta, rEff, meff, vrel, dt, pairShear[k], force, nxFt, pairTally);
                } else {
                    contactForce<Hertz>(law, nrm, delta, rEff, meff, vrel, dt, pairShear[k], force, nxFt, pairTally);
                }
                // i's side is summed here (contacts come in ascending i, then j); j's side is
                // kept for pass 2. n x Ft is the same seen from j (both factors change sign).
                Vec3 ti = (ri - h) * nxFt, tj = (rj - h) * nxFt;
                if (law.muR > 0.0) {
                    const Vec3 wj(qj.wx, qj.wy, qj.wz);
                    const Vec3 mr = rollingTorque(law.muR, rEff, force.dot(nrm), nrm, wi - wj,
                                                  sim.m_invI[i] + sim.m_invI[j], dt, pairTally.friction);
                    ti -= mr;  // torque +mr on i, -mr on j
                    tj += mr;
                }
                const std::int64_t li = i - b * kBlock;
                fLoc[li] += force;
                tLoc[li] -= ti;
                pairOut[revPos[k]] = {force, tj};
            }
        }
        // Walls, per particle of the block (they do not depend on the pairs).
        Tally tally;
        for (std::int64_t i = b * kBlock; i < iEnd; ++i) {
            const PosR& pr = posr[i];
            const double ri = pr.r;
            Vec3 f = fLoc[i - b * kBlock];
            Vec3 t = tLoc[i - b * kBlock];
            // Walls: collect touching features.
            const Vec3 c(pr.x, pr.y, pr.z);
            int nh = 0;
            // Planes: the candidates of the lists, in ascending order (all of them before
            // the first build).
            const std::uint32_t mask = i < static_cast<std::int64_t>(planeMask.size()) ? planeMask[i] : ~std::uint32_t{0};
            for (int p = 0; p < nPlanes; ++p) {
                if (p < static_cast<int>(kMaskPlanes) && !((mask >> p) & 1u)) continue;
                const Plane& pl = planes[p];
                const double sd = (c - pl.point).dot(pl.normal);
                if (sd < ri && nh < kMaxHits)
                    hits[nh++] = {c - sd * pl.normal, pl.normal, sd, pl.material, 0, -1 - p};
            }
            const double r2 = ri * ri;
            for (std::int32_t q = wallStart[i]; q < wallStart[i + 1]; ++q) {
                const std::int32_t tri = wallTri[q];
                const auto& tv = mesh.triangles[tri];
                const auto cp = detail::closestPointOnTriangle(c, mesh.vertices[tv[0]],
                                                               mesh.vertices[tv[1]], mesh.vertices[tv[2]]);
                const Vec3 dv = c - cp.point;
                const double d2 = dv.squaredNorm();
                if (d2 >= r2 || nh >= kMaxHits) continue;
                const double dist = std::sqrt(d2);
                const Vec3 nrm = dist > 0.0 ? Vec3(dv / dist) : topo.normal[tri];
                // Accept an edge or vertex only inside its Voronoi region (else a face or another
                // feature of the surface is the true closest one and is found through its own
                // triangle): edge: the direction is not on the inner side of either adjacent
                // face; vertex: it has no positive component along any incident edge.
                constexpr double eps = 1e-6;
                std::uint8_t kind = 0;
                std::int32_t id = tri;
                if (cp.feature >= TriFeature::Edge0 && cp.feature <= TriFeature::Edge2) {
                    const int side = static_cast<int>(cp.feature) - static_cast<int>(TriFeature::Edge0);
                    const std::int32_t e = topo.edgeId[tri][side];
                    bool ok = true;
                    for (std::int32_t a = topo.edgeTriStart[e]; a < topo.edgeTriStart[e + 1]; ++a)
                        if (nrm.dot(topo.edgeOutward[topo.edgeTri[a]][topo.edgeSide[a]]) < -eps) ok = false;
                    if (!ok) continue;
                    kind = 1;
                    id = e;
                } else if (cp.feature >= TriFeature::Vertex0) {
                    const int corner = static_cast<int>(cp.feature) - static_cast<int>(TriFeature::Vertex0);
                    const std::int32_t vtx = tv[corner];
                    bool ok = true;
                    for (std::int32_t a = topo.vertexEdgeStart[vtx]; a < topo.vertexEdgeStart[vtx + 1]; ++a)
                        if (nrm.dot(topo.vertexEdgeDir[a]) > eps) ok = false;
                    if (!ok) continue;
                    kind = 2;
                    id = vtx;
                }
                hits[nh++] = {cp.point, nrm, dist, topo.triMaterial[tri], kind, id};
            }
            if (nh > 1) {
                // Deterministic order: faces/planes, edges, vertices; then nearest first.
                std::sort(hits, hits + nh, [](const WallHit& a, const WallHit& b) {
                    if (a.kind != b.kind) return a.kind < b.kind;
                    if (a.dist != b.dist) return a.dist < b.dist;
                    return a.id < b.id;
                });
                // One contact per contact point: a sphere on a shared edge or vertex sees the same
                // point from each triangle.
                const double tol2 = 1e-10 * r2;
                int w = 0;
                for (int h = 0; h < nh; ++h) {
                    bool dup = false;
                    for (int a = 0; a < w; ++a)
                        if ((hits[a].point - hits[h].point).squaredNorm() < tol2) dup = true;
                    if (!dup) hits[w++] = hits[h];
                }
                nh = w;
            }
            const int nOld = slotCount[i];
            if (nh == 0 && nOld == 0) {  // no wall contact now or before (most particles)
                sim.m_f[i] = f;
                sim.m_t[i] = t;
                continue;
            }
            const Motion& qm = motion[i];
            const Vec3 vi(qm.vx, qm.vy, qm.vz), wi(qm.wx, qm.wy, qm.wz);
            const double mi = sim.m_m[i];
            // Tangential history: each contact takes over the old slot with the closest normal
            // (cos > 0.5), so a contact that slides from one triangle onto the next keeps it.
            Vec3 oldN[kWallSlots], oldS[kWallSlots];
            bool claimed[kWallSlots] = {false, false, false, false};
            for (int a = 0; a < nOld; ++a) {
                oldN[a] = slotNormal[i * kWallSlots + a];
                oldS[a] = slotShear[i * kWallSlots + a];
            }
            int nNew = 0;
            for (int h = 0; h < nh; ++h) {
                const WallHit& hit = hits[h];
                int best = -1;
                double bestDot = 0.5;
                for (int a = 0; a < nOld; ++a)
                    if (!claimed[a] && oldN[a].dot(hit.normal) > bestDot) {
                        bestDot = oldN[a].dot(hit.normal);
                        best = a;
                    }
                Vec3 shear = Vec3::Zero();
                if (best >= 0) {
                    claimed[best] = true;
                    shear = oldS[best];
                }
                const double lever = std::max(hit.dist, 0.0);
                const double delta = ri - hit.dist;
                const Vec3 vrel = vi - lever * wi.cross(hit.normal);
                const CompiledLaw& law = compiled[sim.m_material[i] * nMaterials + hit.material];
                Vec3 force, nxFt;
                if (law.hertz)
                    contactForce<true>(law, hit.normal, delta, ri, mi, vrel, dt, shear, force, nxFt, tally);
                else
                    contactForce<false>(law, hit.normal, delta, ri, mi, vrel, dt, shear, force, nxFt, tally);
                f += force;
                t -= lever * nxFt;
                if (law.muR > 0.0)
                    t += rollingTorque(law.muR, ri, force.dot(hit.normal), hit.normal, wi, sim.m_invI[i], dt,
                                       tally.friction);
                if (nNew < kWallSlots) {
                    slotNormal[i * kWallSlots + nNew] = hit.normal;
                    slotShear[i * kWallSlots + nNew] = shear;
                    slotEnergy[i * kWallSlots + nNew] = springEnergy(law, delta, ri, shear);
                    ++nNew;
                }
            }
            slotCount[i] = static_cast<std::uint8_t>(nNew);
            sim.m_f[i] = f;
            sim.m_t[i] = t;
        }
        blockFriction[b] = pairTally.friction + tally.friction;
        blockDamping[b] = pairTally.damping + tally.damping;
        blockSeconds[b] += omp_get_wtime() - clock0;
    }
    }
#pragma omp barrier
    // Pass 2: each particle takes its share of the pairs where it is the second particle
    // (ascending first particle), after its own pairs and walls: a fixed order.
    forOwnParticles(n, [&](std::int64_t i) {
        const std::int32_t q0 = revStart[i], q1 = revStart[i + 1];
        if (q0 == q1) return;
        Vec3 f = sim.m_f[i], t = sim.m_t[i];
        for (std::int32_t q = q0; q < q1; ++q) {
            f -= pairOut[q].f;
            t -= pairOut[q].tj;
        }
        sim.m_f[i] = f;
        sim.m_t[i] = t;
    });
    }
}

void Simulation::Impl::computeForces(Simulation& sim, int nt, double stepDt) {
    const auto n = static_cast<std::int64_t>(sim.size());
    const double dt = stepDt;
    const std::int64_t nb = (n + kBlock - 1) / kBlock;
    blockFriction.assign(static_cast<std::size_t>(nb), 0.0);
    blockDamping.assign(static_cast<std::size_t>(nb), 0.0);
    if (!motionFresh) {  // else the integration loop has just written them
        posr.resize(static_cast<std::size_t>(n));
        motion.resize(static_cast<std::size_t>(n));
#pragma omp parallel num_threads(nt)
        forOwnParticles(n, [&](std::int64_t i) { refreshRecords(sim, i); });
    }
    motionFresh = false;
    // One kernel per model combination, chosen here, outside the loops.
    bool anyHertz = false, anyLinear = false;
    for (std::size_t k = 0; k < compiled.size(); ++k)
        if (lawSet[k]) (compiled[k].hertz ? anyHertz : anyLinear) = true;
    if (anyHertz && anyLinear)
        forcePass<false, true>(sim, nt, dt);
    else if (anyHertz)
        forcePass<true, false>(sim, nt, dt);
    else
        forcePass<false, false>(sim, nt, dt);
    for (std::int64_t b = 0; b < nb; ++b) {
        dissFriction += blockFriction[b];
        dissDamping += blockDamping[b];
    }

    for (auto& mod : sim.m_modules) mod->addForces(sim);

    // PFC local damping: F_k -= alpha |F_k| sign(v_k) (Cundall 1987), on forces and torques.
    const double alpha = sim.m_settings.localDamping;
    if (alpha > 0.0) {
#pragma omp parallel for num_threads(nt) schedule(static)
        for (std::int64_t b = 0; b < nb; ++b) {
            double diss = 0.0;
            const std::int64_t iEnd = std::min(n, (b + 1) * kBlock);
            for (std::int64_t i = b * kBlock; i < iEnd; ++i) {
                if (sim.m_flags[i] & FlagFixed) continue;
                for (int k = 0; k < 3; ++k) {
                    const double df = alpha * std::abs(sim.m_f[i][k]);
                    const double vk = sim.m_v[i][k];
                    if (vk != 0.0) {
                        sim.m_f[i][k] -= std::copysign(df, vk);
                        diss += df * std::abs(vk) * dt;
                    }
                    const double dtq = alpha * std::abs(sim.m_t[i][k]);
                    const double wk = sim.m_w[i][k];
                    if (wk != 0.0) {
                        sim.m_t[i][k] -= std::copysign(dtq, wk);
                        diss += dtq * std::abs(wk) * dt;
                    }
                }
            }
            blockDamping[b] = diss;
        }
        for (std::int64_t b = 0; b < nb; ++b) dissDamping += blockDamping[b];
    }
}

// Elastic energy stored now: normal springs (linear 1/2 kn delta^2, Hertz 8/15 E* sqrt(R*)
// delta^2.5) and shear springs 1/2 |Fs|^2 / k_t.
double Simulation::Impl::elasticEnergy(const Simulation& sim) const {
    double e = 0.0;
    const auto n = static_cast<std::int64_t>(sim.size());
    if (!listsValid) {
        // Before the first force evaluation: particle springs from the geometry (no shear yet);
        // wall springs are known after the first run() call (run(0) is enough).
        for (const auto& [i, j] : sim.neighbourPairs(0.0)) {
            const ContactLaw* law = sim.contactLaw(sim.m_material[i], sim.m_material[j]);
            if (!law) continue;
            const double rs = sim.m_r[i] + sim.m_r[j];
            const double dist = (sim.m_x[i] - sim.m_x[j]).norm();
            e += springEnergy(detail::compileLaw(*law), rs - dist, sim.m_r[i] * sim.m_r[j] / rs, Vec3::Zero());
        }
        return e;
    }
    for (std::int64_t i = 0; i < n; ++i) {
        for (std::int32_t k = pairStart[i]; k < pairStart[i + 1]; ++k) {
            const std::int32_t j = pairJ[k];
            const double rs = sim.m_r[i] + sim.m_r[j];
            const double dist = (sim.m_x[i] - sim.m_x[j]).norm();
            if (dist >= rs) continue;
            e += springEnergy(compiled[pairLaw[k]], rs - dist, sim.m_r[i] * sim.m_r[j] / rs, pairShear[k]);
        }
    }
    for (std::int64_t i = 0; i < n; ++i)
        for (int a = 0; a < slotCount[i]; ++a) e += slotEnergy[i * kWallSlots + a];
    return e;
}

}  // namespace rockslide::dem
