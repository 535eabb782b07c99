// data_batch_reader.h: the data reader's fast paths, for the rate-series
// reader (and the tests and fuzzers that check them against Next): rows of
// time and output in batches, and byte ranges of one file read in parallel.
// Internal to io/: not installed.
#pragma once

#include "io/csv.h"

namespace gyrocal {

class DataBatchReader : public DataReader {
 public:
  using DataReader::DataReader;
  // The data rows in the byte range [begin, end) of the file `whole` reads;
  // begin and end at line starts, line() counting from the range's start.
  DataBatchReader(const DataBatchReader& whole, int64_t begin, int64_t end) : DataReader(whole, begin, end) {}
  using DataReader::NextBatch;
  using DataReader::Restart;
};

}  // namespace gyrocal
