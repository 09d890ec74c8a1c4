// Process-wide allocator setting for programs that run many offsets: keep freed working memory for reuse.
#pragma once

namespace vepro::amobs {

// By default glibc hands the top of the heap back to the kernel whenever more than 128 KiB is free there
// and serves every block over 128 KiB by mmap, so each offset page-faults its working memory in afresh
// (Table 5-3 on 5000-point curves: 583 ms instead of 192 ms, docs/design/vm.md). This keeps freed memory in the
// process up to 1 GiB and maps only blocks of 32 MiB and more. Call once at program start, before threads
// exist; it changes the whole process, so a library never calls it for its host. A no-op off glibc.
void keep_freed_memory();

}  // namespace vepro::amobs
