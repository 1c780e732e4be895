/* The PIL link between tools/crf-pil (host) and this firmware, over UART0, little-endian.
 *
 * Frame: magic (1 byte, PIL_MAGIC), type (1), payload length (u16), sequence number (u32), the
 * payload, then CRC-32 (IEEE, reflected 0xEDB88320, as crf::snapshot::crc32) of everything
 * before it (u32).
 *
 * firmware -> host  HELLO   protocol version, sizeof(CrfControllerParams), sizeof(CrfDiagnostics),
 *                           the calibration windows, crf_version()
 * host -> firmware  START   the CrfControllerParams, byte for byte
 * firmware -> host  READY   crf_controller_create's status
 * host -> firmware  SAMPLE  seq k: t_k, h (0: the last point, no advance), q[2], q_dot[2]
 * firmware -> host  OUTPUT  seq k: u_F[2], e1[2] (CrfDiagnostics), SysTick ticks of the
 *                           controller's sample and advance
 * host -> firmware  END
 * firmware -> host  DONE    stack high-water marks of the samples (whole stack; below the main
 *                           loop's frame) and of crf_controller_create (whole stack)
 * firmware -> host  ERROR   code, expected seq, received seq, a message; then the firmware exits
 * firmware -> host  FAULT   the HardFault's stacked frame, CFSR, HFSR; then the firmware exits
 */
#ifndef PIL_PROTOCOL_H
#define PIL_PROTOCOL_H

#define PIL_MAGIC 0xC5u
#define PIL_VERSION 1u
#define PIL_HEADER 8u
#define PIL_MAX_PAYLOAD 2048u

enum {
    PIL_START = 0x01,
    PIL_SAMPLE = 0x02,
    PIL_END = 0x03,
    PIL_HELLO = 0x81,
    PIL_READY = 0x82,
    PIL_OUTPUT = 0x83,
    PIL_DONE = 0x84,
    PIL_ERROR = 0xEE,
    PIL_FAULT = 0xEF,
};

enum {
    PIL_ERR_MAGIC = 1,
    PIL_ERR_LENGTH = 2,
    PIL_ERR_CRC = 3,
    PIL_ERR_SEQUENCE = 4,
    PIL_ERR_TYPE = 5,
    PIL_ERR_SIZE = 6,
    PIL_ERR_CONTROLLER = 7,
};

/* Loop lengths of the two calibration windows (each iteration: subs + bne, 2 instructions). */
#define PIL_CALIBRATION_SHORT 1000u
#define PIL_CALIBRATION_LONG 101000u

#endif
