// Which engines are compiled in, and their factories.
#include "bench/peers/peer.h"
#include "bench/peers/peer_factories.h"

namespace fulcrum::peers {

// ---------------------------------------------------------------------------
// Registry
// ---------------------------------------------------------------------------

std::vector<std::string> availablePeers() {
  std::vector<std::string> out{"fulcrum"};
#ifdef FULCRUM_PEER_MUJOCO
  out.push_back("mujoco");
  out.push_back("mujoco-fused");
#endif
#ifdef FULCRUM_PEER_DART
  out.push_back("dart");
#endif
#ifdef FULCRUM_PEER_BULLET
  out.push_back("bullet");
#endif
#ifdef FULCRUM_PEER_SIMBODY
  out.push_back("simbody");
#endif
#ifdef FULCRUM_PEER_KDL
  out.push_back("kdl");
#endif
#ifdef FULCRUM_PEER_ODE
  out.push_back("ode");
#endif
  return out;
}

std::unique_ptr<Peer> makePeer(const std::string& engine, const PeerSpec& spec, std::string* error) {
  try {
    if (engine == "fulcrum") return makeFulcrumPeer(spec);
#ifdef FULCRUM_PEER_MUJOCO
    if (engine == "mujoco") return makeMujocoPeer(spec);
    if (engine == "mujoco-fused") return makeMujocoFusedPeer(spec);
#endif
#ifdef FULCRUM_PEER_DART
    if (engine == "dart") return makeDartPeer(spec);
#endif
#ifdef FULCRUM_PEER_BULLET
    if (engine == "bullet") return makeBulletPeer(spec);
#endif
#ifdef FULCRUM_PEER_SIMBODY
    if (engine == "simbody") return makeSimbodyPeer(spec);
#endif
#ifdef FULCRUM_PEER_KDL
    if (engine == "kdl") return makeKdlPeer(spec);
#endif
#ifdef FULCRUM_PEER_ODE
    if (engine == "ode") return makeOdePeer(spec);
#endif
    if (error) *error = "engine '" + engine + "' is not compiled in";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    if (error) *error = what.rfind(engine + ":", 0) == 0 ? what : engine + ": " + what;
  }
  return nullptr;
}

}  // namespace fulcrum::peers
