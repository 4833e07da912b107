// tests/cross/float_use.cpp — deliberately forbidden code for cross.checker_catches_float.
//
// A float multiply and divide on values only known at run time: with -mfloat-abi=soft on Cortex-M0+ these
// become calls to __aeabi_fmul and __aeabi_fdiv, which the checker must reject by name.
extern "C" float glint_cross_float_use(const float* a, const float* b) { return a[0] * b[0] / b[1]; }
