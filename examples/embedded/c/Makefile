# PIL firmware for QEMU's mps2-an500 (CPU=cortex-m7) or mps2-an386 (CPU=cortex-m4).
#   make LIB=<path of libcrf_controller.a> CPU=cortex-m7 OUT=<dir>   the real controller
#   make CONTROLLER=stub CPU=cortex-m7 OUT=<dir>                      a C stand-in (link, UART)
CPU ?= cortex-m7
ROOT := $(abspath ../../..)
OUT ?= $(ROOT)/target/pil/$(CPU)$(if $(filter stub,$(CONTROLLER)),-stub)
CONTROLLER ?= lib
CC := arm-none-eabi-gcc
SIZE := arm-none-eabi-size

# Hard-float ABI as the Rust target thumbv7em-none-eabihf: doubles in d0-d7. The M7's FPU
# (fpv5-d16) has double precision; the M4's (fpv4-sp-d16) single only, so there f64 is software.
FPU_cortex-m7 := fpv5-d16
FPU_cortex-m4 := fpv4-sp-d16
ARCH := -mcpu=$(CPU) -mthumb -mfloat-abi=hard -mfpu=$(FPU_$(CPU))
CFLAGS := $(ARCH) -std=c99 -O2 -g -Wall -Wextra -Werror -ffunction-sections -fdata-sections \
    -Wa,--noexecstack \
    -I$(ROOT)/include
LDFLAGS := $(ARCH) -nostartfiles --specs=nano.specs --specs=nosys.specs -T mps2.ld \
    -Wl,--gc-sections -Wl,-Map=$(OUT)/pil.map

SRCS := startup.c board.c crc32.c pil.c
ifeq ($(CONTROLLER),stub)
SRCS += stub_controller.c
LIBS :=
else
LIBS := $(LIB)
endif
OBJS := $(SRCS:%.c=$(OUT)/%.o)

$(OUT)/pil.elf: $(OBJS) mps2.ld $(LIBS)
	$(CC) $(LDFLAGS) $(OBJS) $(LIBS) -lm -o $@
	$(SIZE) $@

$(OUT)/%.o: %.c board.h crc32.h pil_protocol.h $(ROOT)/include/crf.h | $(OUT)
	$(CC) $(CFLAGS) -c $< -o $@

$(OUT):
	mkdir -p $@
