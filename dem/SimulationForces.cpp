// Force evaluation: (1) per block of particles, gravity, each touching pair of the half
// neighbour list once (the first particle's share summed at once, the second's appended to the
// link from this block to the second's, which may be this block) and the wall contacts; (2)
// per block (its finish), each particle takes the shares of the links into its block, in
// ascending first particle; then the modules; then local damping. Every sum runs in a fixed
// order and only its owner writes it, so results are bit-identical for any number of threads,
// with no atomic sums and no reduction: the threads only flag which blocks' pass 1 is done.
//
// The contact law (normal, shear, damping, rolling resistance) is in detail/ContactKernel.hpp;
// pairs (n from j to i, overlap delta = r_i + r_j - |x_i - x_j|) run it over a batch of the
// block's touching pairs in SIMD lanes, and so do walls over the block's wall contacts (the
// features each sphere touches and their histories found first, per particle).
// Torque on each sphere: lever arm to the contact point (r - delta/2 for pairs, |x - p| walls).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "dem/detail/KickDrift.hpp"
#include "dem/detail/SimulationImpl.hpp"
#include "dem/detail/TriangleGeometry.hpp"
#include "dem/contact/SubModels.hpp"

namespace rockslide::dem {
namespace {

constexpr std::int64_t kBlock = kParticleBlock;
static_assert((kBlock & (kBlock - 1)) == 0, "a block's index of a particle is its place's low bits");

struct Tally {
    double friction = 0.0, damping = 0.0;
};

// A candidate wall contact of one sphere.
struct WallHit {
    Vec3 point;     // closest point on the wall
    Vec3 normal;    // unit, wall -> sphere centre
    double dist;    // signed distance centre - wall along normal
    std::int32_t material;
    std::uint8_t kind;  // 0 face/plane, 1 edge, 2 vertex
    std::int32_t id;    // feature id (for a deterministic order)
    double mu;          // the triangle's own friction (a friction map), < 0: the law's
};

constexpr int kMaxHits = 24;
constexpr std::int32_t kPairChunk = 64;  // contacts per pair-kernel call

// Stored in a contact's springs: the normal model's energy and the tangential spring's.
double springEnergy(const CompiledLaw& law, double delta, double rEff, const Vec3& shear) {
    double e = 0.0;
    contact::withComposed(law, [&]<class Model>() {
        using N = typename Model::Normal;
        e = N::energy(law, delta, rEff) +
            Model::Tangential::energy(shear.squaredNorm(), N::tangentialStiffness(law, delta, rEff));
    });
    return e;
}

}  // namespace

template <bool Mixed>
void Simulation::Impl::forcePass(Simulation& sim, int nt, double dt, bool anyRolling) {
    const auto n = static_cast<std::int64_t>(sim.size());
    const std::int64_t nb = (n + kBlock - 1) / kBlock;
    const Vec3 g = sim.m_settings.gravity;
    const WallMesh& mesh = sim.m_mesh;
    Placed& P = placed;
    const int nPlanes = static_cast<int>(planes.size());
    const double* triMu = wallFriction.empty() ? nullptr : wallFriction.data();
    if (touchScratch.size() < static_cast<std::size_t>(nt)) touchScratch.resize(static_cast<std::size_t>(nt));
    if (blockSeconds.size() != static_cast<std::size_t>(nb)) blockSeconds.assign(static_cast<std::size_t>(nb), 0.0);
    // Pass 1: pairs, each once. First a branch-free sweep over the block's list entries keeps
    // the touching ones (most entries are not touching, and an unpredictable branch per entry
    // costs more than the distance check), then the contacts are computed from that short list.
    //
    // Pass 2 (a block's finish): its particles take the shares of the pairs where they are the
    // second particle, in ascending first particle (links in ascending source block, each in
    // the order its pairs were computed), after their own pairs and walls: the order of the
    // sums is the lists' alone. With fuseKick, then the next step's kick and drift (run()).
    // A block's finish follows its pass 1 at once, its data still in the core's caches, if
    // the sources of its links are done (flagged; a part runs in ascending order and links run
    // to later blocks, so within a part they are); else it is deferred, and done after the
    // first later pass 1 that finds them done, or at the end. The kick cannot change what
    // another block reads: only the block itself and the sources of its links read its
    // particles in pass 1 (every list entry, touching or not, makes a link).
    if (blockDoneSize != nb) {
        blockDone = std::make_unique<std::atomic<std::uint32_t>[]>(static_cast<std::size_t>(nb));
        for (std::int64_t b = 0; b < nb; ++b) blockDone[b].store(passNumber, std::memory_order_relaxed);
        blockDoneSize = nb;
    }
    const std::uint32_t pass = ++passNumber;
    pass1Share.reset(partRanges);  // a part's tail first (planPartition)
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double maxDisp2 = 0.0;
    double lx = kInf, ly = kInf, lz = kInf, hx = -kInf, hy = -kInf, hz = -kInf;
#pragma omp parallel num_threads(nt) reduction(max : maxDisp2, hx, hy, hz) reduction(min : lx, ly, lz)
    {
    const int tid = omp_get_thread_num();
    std::vector<std::int32_t>& touchK = touchScratch[static_cast<std::size_t>(tid)].k;
    std::vector<std::uint8_t>& code = touchScratch[static_cast<std::size_t>(tid)].code;
    // The block's sums: gravity and own pairs (walls are added after); one more for the SIMD
    // sums' fourth lane (sumPairResults).
    Vec3 fLoc[kBlock + 1], tLoc[kBlock + 1];
    WallHit hits[kMaxHits];
    const bool fuse = fuseKick;
    const detail::KickArrays kick{P.flags.data(), P.invM.data(), P.invI.data(), P.f.data(), P.t.data(),
                                  xRef.data(),    &posr.data()->x, &motion.data()->vx};
    auto finish = [&](std::int64_t b) {
        const std::int64_t i0 = b * kBlock, iEnd = std::min(n, i0 + kBlock);
        const std::int32_t q0 = targetStart[b], q1 = targetStart[b + 1];
        Vec3* f = P.f.data() + i0;
        Vec3* t = P.t.data() + i0;
        for (std::int32_t q = q0; q < q1; ++q) {
            const std::int32_t l = targetLink[q];
            for (std::int32_t e = linkStart[l]; e < linkEnd[l]; ++e) {
                const Share& sh = shares[e];
                f[sh.j] -= sh.f;
                t[sh.j] -= sh.tj;
            }
        }
        if (!fuse) return;
        // The free particles in SIMD lanes (not the last of the arrays: see kickDriftFree),
        // the others one at a time; the same bits either way.
        for (std::int64_t i = i0; i < iEnd;) {
            detail::DriftBounds bounds{maxDisp2, {lx, ly, lz}, {hx, hy, hz}};
            i = detail::kickDriftFree(kick, i, std::min(iEnd, n - 1), dt, bounds);
            maxDisp2 = bounds.max2;
            lx = bounds.lo[0], ly = bounds.lo[1], lz = bounds.lo[2];
            hx = bounds.hi[0], hy = bounds.hi[1], hz = bounds.hi[2];
            if (i < iEnd) {
                detail::widenDrift(kickDrift(i, true, dt, P.f[i], P.t[i]), maxDisp2, lx, ly, lz, hx, hy, hz);
                ++i;
            }
        }
    };
    // The blocks of b's incoming links are done (pass 1).
    auto ready = [&](std::int64_t b) {
        for (std::int32_t q = targetStart[b]; q < targetStart[b + 1]; ++q) {
            const std::int32_t src = linkSource[targetLink[q]];
            if (src != b && blockDone[src].load(std::memory_order_acquire) != pass) return false;
        }
        return true;
    };
    std::vector<std::int64_t>& deferred = touchScratch[static_cast<std::size_t>(tid)].deferred;
    deferred.clear();
    auto pass1 = [&](std::int64_t b) {
        const double clock0 = omp_get_wtime();
        const std::int64_t iEnd = std::min(n, (b + 1) * kBlock);
        const std::int32_t kBegin = pairStart[b * kBlock], kEnd = pairStart[iEnd];
        for (std::int64_t i = b * kBlock; i < iEnd; ++i) {
            fLoc[i - b * kBlock] = P.m[i] * g;
            tLoc[i - b * kBlock].setZero();
        }
        for (std::int32_t l = blockLink[b]; l < blockLink[b + 1]; ++l) linkEnd[l] = linkStart[l];
        touchK.resize(static_cast<std::size_t>(kEnd - kBegin));
        code.resize(static_cast<std::size_t>(kEnd - kBegin));
        detail::touchingPairs(&posr.data()->x, pairI.data(), pairJ.data(), pairTouch.data(), kBegin, kEnd, code.data());
        std::int32_t nTouch = 0;
        for (std::int32_t k = kBegin; k < kEnd; ++k) {
            const std::uint8_t c = code[static_cast<std::size_t>(k - kBegin)];
            if (c & 2) {  // separated (rare): the history ends
                pairShear[k].setZero();
            }
            touchK[nTouch] = k;
            nTouch += c & 1;
        }
        // The kernel over the block's touching pairs (it reads their inputs in place), then
        // their results summed and stored in the contacts' order (ascending i, then j): i's
        // side is summed here, j's appended to the link to j's block, for pass 2.
        detail::PairSource src{touchK.data(),           pairI.data(),         pairJ.data(),
                               &posr.data()->x,         &motion.data()->vx,   P.invI.data(),
                               pairShear.data()->data(), &pairConst.data()->meff, pairLaw.data()};
        detail::PairBatch& batch = touchScratch[static_cast<std::size_t>(tid)].batch;
        detail::PairSums sums{pairI.data(), pairJ.data(), pairLink.data(), linkEnd.data(), shares.data(),
                              pairShear.data()->data(), fLoc[0].data(), tLoc[0].data(), b * kBlock,
                              static_cast<std::int32_t>(kBlock - 1), {}};
        // In chunks of kPairChunk contacts: a chunk's inputs and results stay in L1.
        for (std::int32_t c0 = 0; c0 < nTouch; c0 += kPairChunk) {
            const std::int32_t nc = std::min(kPairChunk, nTouch - c0);
            src.k = touchK.data() + c0;
            if constexpr (Mixed) {
                batch.reserve(nc);
                for (std::int32_t c = 0; c < nc; ++c) {
                    const CompiledLaw& law = compiled[pairLaw[src.k[c]]];
                    contact::withComposed(law, [&]<class Model>() {
                        detail::pairContactOf<Model, true>(src, batch.data.data(), batch.cap, c, law, dt);
                    });
                }
            } else {
                detail::pairKernelComposed(src, nc, compiled.data(), uniformPairLaw, pairNormal, pairTangential,
                                           anyRolling, dt, batch);
            }
            detail::sumPairResults(batch, src.k, nc, sums);
        }
        // Walls, per particle of the block (they do not depend on the pairs).
        Tally tally;
        detail::WallBatch& wb = touchScratch[static_cast<std::size_t>(tid)].walls;
        wb.clear();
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
                    hits[nh++] = {c - sd * pl.normal, pl.normal, sd, pl.material, 0, -1 - p, -1.0};
            }
            const double r2 = ri * ri;
            for (std::int32_t q = wallStart[i]; q < wallStart[i + 1]; ++q) {
                const std::int32_t tri = wallTri[q];
                // No nearer than its plane (inflated by 1e-9: never rejects what the exact test keeps).
                if (!topo.triDegenerate[tri] &&
                    std::abs(topo.normal[tri].dot(c - topo.triCentre[tri])) > ri * (1.0 + 1e-9))
                    continue;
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
                hits[nh++] = {cp.point, nrm, dist, topo.triMaterial[tri], kind, id, triMu ? triMu[tri] : -1.0};
            }
            if (nh > 1) {
                // Deterministic order: faces/planes, edges, vertices; then nearest first. An
                // insertion sort: nh is 2 or 3 (std::sort's set-up cost more than the sort).
                auto before = [](const WallHit& a, const WallHit& b) {
                    if (a.kind != b.kind) return a.kind < b.kind;
                    if (a.dist != b.dist) return a.dist < b.dist;
                    return a.id < b.id;
                };
                for (int h = 1; h < nh; ++h)
                    for (int a = h; a > 0 && before(hits[a], hits[a - 1]); --a) std::swap(hits[a], hits[a - 1]);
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
                P.f[i] = f;
                P.t[i] = t;
                continue;
            }
            const Motion& qm = motion[i];
            const Vec3 vi(qm.vx, qm.vy, qm.vz), wi(qm.wx, qm.wy, qm.wz);
            const double mi = P.m[i];
            // Tangential history: each contact takes over the old slot with the closest normal
            // (cos > 0.5), so a contact that slides from one triangle onto the next keeps it.
            Vec3 oldN[kWallSlots], oldS[kWallSlots];
            bool claimed[kWallSlots] = {false, false, false, false};
            for (int a = 0; a < nOld; ++a) {
                oldN[a] = slotNormal[i * kWallSlots + a];
                oldS[a] = slotShear[i * kWallSlots + a];
            }
            wb.beginParticle(static_cast<std::int32_t>(i - b * kBlock));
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
                const Vec3& nw = hit.normal;
                wb.add({nw.x(), nw.y(), nw.z(), delta, ri, mi, vrel.x(), vrel.y(), vrel.z(), shear.x(), shear.y(),
                        shear.z()},
                       lever, P.material[i] * nMaterials + hit.material, hit.mu);
            }
        }
        // The law over all the block's wall contacts, then their results summed per particle
        // in the contacts' order.
        wb.runLaws(compiled.data(), dt);
        for (std::int32_t p = 0; p < wb.particles(); ++p) {
            const std::int64_t i = b * kBlock + wb.particle(p);
            Vec3 f = fLoc[i - b * kBlock];
            Vec3 t = tLoc[i - b * kBlock];
            const double ri = posr[i].r;
            const Motion& qm = motion[i];
            const Vec3 wi(qm.wx, qm.wy, qm.wz);
            int nNew = 0;
            for (std::int32_t c = wb.first(p); c < wb.first(p + 1); ++c) {
                const detail::ContactIn in = wb.in(c);
                const detail::ContactOut out = wb.out(c);
                const CompiledLaw& law = compiled[wb.law(c)];
                const double lever = wb.lever(c);
                const Vec3 nw(in.nx, in.ny, in.nz);
                tally.friction -= out.slideWork;
                tally.friction -= out.springCap;
                tally.damping += out.damp;
                const Vec3 shear(out.sx, out.sy, out.sz);
                const Vec3 force(out.fx, out.fy, out.fz);
                f += force;
                t -= lever * Vec3(out.tx, out.ty, out.tz);
                if (law.muR > 0.0) {
                    Vec3 m;
                    double diss;
                    detail::rollingLaw(law.muR, ri, force.dot(nw), nw.x(), nw.y(), nw.z(), wi.x(), wi.y(), wi.z(),
                                       P.invI[i], dt, m.x(), m.y(), m.z(), diss);
                    t += m;
                    tally.friction += diss;
                }
                if (nNew < kWallSlots) {
                    slotNormal[i * kWallSlots + nNew] = nw;
                    slotShear[i * kWallSlots + nNew] = shear;
                    slotEnergy[i * kWallSlots + nNew] = springEnergy(law, in.delta, ri, shear);
                    ++nNew;
                }
            }
            slotCount[i] = static_cast<std::uint8_t>(nNew);
            P.f[i] = f;
            P.t[i] = t;
        }
        // The pairs' tallies, per lane (contact c in lane c % 4) and then over the lanes.
        auto lanes = [&sums](int a) {
            return (sums.tally[a][0] + sums.tally[a][1]) + (sums.tally[a][2] + sums.tally[a][3]);
        };
        blockFriction[b] = ((lanes(2) - lanes(0)) - lanes(1)) + tally.friction;
        blockDamping[b] = lanes(3) + tally.damping;
        blockDone[b].store(pass, std::memory_order_release);
        blockSeconds[b] += omp_get_wtime() - clock0;
    };
    auto timedFinish = [&](std::int64_t b) {
        const double clock0 = omp_get_wtime();
        finish(b);
        blockSeconds[b] += omp_get_wtime() - clock0;
    };
    // The blocks in the order of the plan, each finished at once if its sources are done,
    // else deferred.
    pass1Share.run(tid, omp_get_num_threads(), [&](std::int64_t b) {
        pass1(b);
        deferred.push_back(b);
        // This block and every deferred one whose sources are done by now.
        std::size_t kept = 0;
        for (const std::int64_t d : deferred)
            if (ready(d))
                timedFinish(d);
            else
                deferred[kept++] = d;
        deferred.resize(kept);
    });
    for (const std::int64_t b : deferred) {
        for (int spin = 0; !ready(b); ++spin)
            if (spin > 64) std::this_thread::yield();
        timedFinish(b);
    }
    }
    if (fuseKick) {
        driftMax2 = maxDisp2;
        driftLo = {lx, ly, lz};
        driftHi = {hx, hy, hz};
    }
}

void Simulation::Impl::computeForces(Simulation& sim, int nt, double stepDt) {
    const auto n = static_cast<std::int64_t>(sim.size());
    const double dt = stepDt;
    const std::int64_t nb = (n + kBlock - 1) / kBlock;
    blockFriction.assign(static_cast<std::size_t>(nb), 0.0);
    blockDamping.assign(static_cast<std::size_t>(nb), 0.0);
    // One kernel per composition of sub-models, chosen here, outside the loops: the pairs' one
    // (pairNormal, pairTangential) if every law of the lists has it, else each contact its own.
    // anyRolling: the pair kernel reads 1/I only if a law resists rolling.
    bool anyRolling = false;
    for (std::size_t k = 0; k < compiled.size(); ++k)
        if (lawSet[k]) anyRolling |= compiled[k].muR > 0.0;
    if (pairModelsMixed)
        forcePass<true>(sim, nt, dt, anyRolling);
    else
        forcePass<false>(sim, nt, dt, anyRolling);
    for (std::int64_t b = 0; b < nb; ++b) {
        dissFriction += blockFriction[b];
        dissDamping += blockDamping[b];
    }

    if (sim.modulesActive()) {  // they work on the public arrays
        scatter(sim, nt);
        for (auto& mod : sim.m_modules)
            if (mod->active()) mod->addForces(sim);
        gatherModuleForces(sim, nt);
    }

    // PFC local damping: F_k -= alpha |F_k| sign(v_k) (Cundall 1987), on forces and torques.
    const double alpha = sim.m_settings.localDamping;
    if (alpha > 0.0) {
        Placed& P = placed;
#pragma omp parallel for num_threads(nt) schedule(static)
        for (std::int64_t b = 0; b < nb; ++b) {
            double diss = 0.0;
            const std::int64_t iEnd = std::min(n, (b + 1) * kBlock);
            for (std::int64_t i = b * kBlock; i < iEnd; ++i) {
                if (P.flags[i] & FlagFixed) continue;
                for (int k = 0; k < 3; ++k) {
                    const double df = alpha * std::abs(P.f[i][k]);
                    const double vk = (&motion[i].vx)[k];
                    if (vk != 0.0) {
                        P.f[i][k] -= std::copysign(df, vk);
                        diss += df * std::abs(vk) * dt;
                    }
                    const double dtq = alpha * std::abs(P.t[i][k]);
                    const double wk = (&motion[i].wx)[k];
                    if (wk != 0.0) {
                        P.t[i][k] -= std::copysign(dtq, wk);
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
    for (std::int64_t p = 0; p < n; ++p) {
        for (std::int32_t k = pairStart[p]; k < pairStart[p + 1]; ++k) {
            const std::int32_t i = order[p], j = order[pairJ[k]];  // places -> particles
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
