#pragma once

namespace orthodyn::cli {

/// CPU seconds this process has used (all threads), for the summaries' "cpu time".
double ProcessCpuSeconds();

}  // namespace orthodyn::cli
