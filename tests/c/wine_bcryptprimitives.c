/* Test-only stand-in for Windows' bcryptprimitives.dll, which Wine 8 lacks: Rust's std on
 * Windows 10+ takes its random bytes (HashMap seeds) from ProcessPrng there. Real Windows has
 * the DLL; this shim goes beside the test hosts under wine and never into an FMU or an archive.
 *
 *   x86_64-w64-mingw32-gcc -shared -o bcryptprimitives.dll wine_bcryptprimitives.c -ladvapi32
 */
#include <windows.h>

/* advapi32's RtlGenRandom, under its export name. */
BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
