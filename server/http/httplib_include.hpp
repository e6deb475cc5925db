#pragma once
// The one way to include httplib.h. It pulls in <resolv.h>, whose `_res` macro breaks Eigen
// headers included after it, so Eigen comes first, here and only here.
#include <Eigen/Core>

#include <httplib.h>
