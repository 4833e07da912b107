// The four block routines GCC's freestanding contract requires (it emits calls to them for struct copies
// and zeroing). Plain loops, compiled with -fno-tree-loop-distribute-patterns so they do not call themselves.
// Linked into every firmware image: the size images (firmware/images/) and the board images alike.
#include <cstddef>
#include <cstdint>

extern "C" {

// Word by word where both ends are word-aligned (the compiler's struct copies are), byte by byte otherwise.
void* memcpy(void* dst, const void* src, std::size_t n) {
    auto* d = static_cast<unsigned char*>(dst);
    const auto* s = static_cast<const unsigned char*>(src);
    if (((reinterpret_cast<std::uintptr_t>(d) | reinterpret_cast<std::uintptr_t>(s)) & 3) == 0) {
        for (; n >= 4; n -= 4, d += 4, s += 4) *reinterpret_cast<std::uint32_t*>(d) = *reinterpret_cast<const std::uint32_t*>(s);
    }
    while (n--) *d++ = *s++;
    return dst;
}

void* memmove(void* dst, const void* src, std::size_t n) {
    auto* d = static_cast<unsigned char*>(dst);
    const auto* s = static_cast<const unsigned char*>(src);
    if (d < s) {
        while (n--) *d++ = *s++;
    } else {
        while (n--) d[n] = s[n];
    }
    return dst;
}

void* memset(void* dst, int c, std::size_t n) {
    auto* d = static_cast<unsigned char*>(dst);
    const auto b = static_cast<unsigned char>(c);
    for (; n > 0 && (reinterpret_cast<std::uintptr_t>(d) & 3) != 0; --n) *d++ = b;
    const std::uint32_t w = 0x01010101u * b;
    for (; n >= 4; n -= 4, d += 4) *reinterpret_cast<std::uint32_t*>(d) = w;
    while (n--) *d++ = b;
    return dst;
}

int memcmp(const void* a, const void* b, std::size_t n) {
    const auto* x = static_cast<const unsigned char*>(a);
    const auto* y = static_cast<const unsigned char*>(b);
    for (; n--; ++x, ++y)
        if (*x != *y) return *x < *y ? -1 : 1;
    return 0;
}
}
