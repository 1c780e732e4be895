#ifndef CRC32_H
#define CRC32_H
#include <stddef.h>
#include <stdint.h>
/* CRC-32 (IEEE 802.3, reflected 0xEDB88320), the checksum of crf::snapshot::crc32. */
uint32_t crc32(const uint8_t *data, size_t len);
#endif
