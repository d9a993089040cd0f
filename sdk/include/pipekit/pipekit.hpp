#pragma once
// Everything a plugin author needs.

#include "pipekit/data.hpp"
#include "pipekit/error.hpp"
#include "pipekit/node.hpp"
#include "pipekit/packet.hpp"
#include "pipekit/params.hpp"
#include "pipekit/plugin.hpp"
#include "pipekit/port.hpp"
#include "pipekit/status.hpp"
#include "pipekit/time.hpp"
#include "pipekit/type.hpp"
#include "pipekit/value.hpp"
#include "pipekit/version.hpp"
