// The batched passes for the x86-64 baseline (or whatever the plugin is built for).
#define EBNN_MLP_BATCH_TARGET baseline
#include "batch_passes.inl"
