// Factories of the adapters (each compiled only when its engine is found).
// They throw std::runtime_error when the engine refuses the model.
#pragma once

#include <memory>

#include "bench/peers/peer.h"

namespace fulcrum::peers {
std::unique_ptr<Peer> makeFulcrumPeer(const PeerSpec& spec);
std::unique_ptr<Peer> makeMujocoPeer(const PeerSpec& spec);
std::unique_ptr<Peer> makeMujocoFusedPeer(const PeerSpec& spec);
std::unique_ptr<Peer> makeDartPeer(const PeerSpec& spec);
std::unique_ptr<Peer> makeBulletPeer(const PeerSpec& spec);
std::unique_ptr<Peer> makeSimbodyPeer(const PeerSpec& spec);
std::unique_ptr<Peer> makeKdlPeer(const PeerSpec& spec);
std::unique_ptr<Peer> makeOdePeer(const PeerSpec& spec);
}  // namespace fulcrum::peers
