// tinyobjloader's implementation (the header Debian's libtinyobjloader-dev installs, float build like its
// libtinyobjloader.so), compiled into the fuzz targets so libFuzzer and the sanitizers see inside it.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
