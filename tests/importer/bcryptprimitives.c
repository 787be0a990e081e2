/* A stand-in for Windows' bcryptprimitives.dll, for the tests under wine only: never shipped.
 *
 * Rust's standard library on Windows imports ProcessPrng from bcryptprimitives.dll (on every
 * Windows 10 and later). Wine 8.0 has no such DLL, so the FMU's DLL would not load there;
 * tests/python/test_platforms.py builds this file into the folder of the importer it runs
 * under wine, where the loader looks first. ProcessPrng fills the buffer from advapi32's
 * RtlGenRandom (SystemFunction036), which wine has.
 */
#include <windows.h>

BOOLEAN NTAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG n = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, n)) return FALSE;
        data += n;
        length -= n;
    }
    return TRUE;
}
